# The simulated mission as a multi-process deployment: one process per component, discovering
# each other over DDS (localhost only), wall-clock time. Same parameters as the composed
# config/systems/sim.yaml (paper scene 1). Run from the repository root:
#   tools/netns-run build/bin/hyfcq launch deploy/sim.yaml
# A goal can also be sent by hand (with goal_sequencer removed):
#   build/bin/hyfcq topic pub goal '{goal_id: 1, position_m: {x: 9.0, y: 0.0, z: 0.0}}'
stop_timeout_s: 5
processes:
  - {name: vehicle_sim, component: vehicle_sim, params: ../config/vehicle_sim.yaml,
     args: [--set, scenario_file=config/scenarios/scene1_block_wall.yaml], restart: on-failure}
  - {name: actuator_bridge, component: actuator_bridge, params: ../config/actuator_bridge.yaml,
     restart: on-failure}
  - {name: mapper, component: mapper, params: ../config/mapper.yaml, restart: on-failure}
  - {name: hybrid_planner, component: hybrid_planner, params: ../config/hybrid_planner.yaml,
     restart: on-failure}
  - {name: ground_tracker, component: ground_tracker, params: ../config/ground_tracker.yaml,
     restart: on-failure}
  - {name: aerial_tracker, component: aerial_tracker, params: ../config/aerial_tracker.yaml,
     restart: on-failure}
  - {name: mode_manager, component: mode_manager, params: ../config/mode_manager.yaml,
     restart: on-failure}
  - {name: mission_monitor, component: mission_monitor, params: sim_monitor.yaml}
  # Sends the scenario's goals after 5 s; when all are reached it exits and the deployment stops.
  - {name: goal_sequencer, component: goal_sequencer, params: sim_goals.yaml, start_delay_s: 1.0,
     stop_all_on_exit: true}
