# Exploration as a multi-process deployment (issue 15): deploy/sim.yaml (paper scene 1, one
# process per component, wall-clock time) with the map empty at the start and vehicle_sim's depth
# camera feeding the mapper, as config/systems/explore_scene1.yaml does composed (the values are
# explained there and in the README, "Exploring a scene without a map"). Run from the
# repository root:
#   tools/netns-run build/bin/hyfcq launch deploy/sim_explore.yaml
stop_timeout_s: 5
processes:
  - {name: vehicle_sim, component: vehicle_sim, params: ../config/vehicle_sim.yaml,
     args: [--set, scenario_file=config/scenarios/scene1_block_wall.yaml, --set, camera_enabled=true],
     restart: on-failure}
  - {name: actuator_bridge, component: actuator_bridge, params: ../config/actuator_bridge.yaml,
     restart: on-failure}
  - {name: mapper, component: mapper, params: ../config/mapper.yaml,
     args: [--set, 'scenario_file=""', --set, 'bounds_min_m=[-1, -3, 0]', --set, 'bounds_max_m=[11, 3, 3]',
            --set, occupancy_threshold=0.7, --set, publish_rate_hz=30],
     restart: on-failure}
  - {name: hybrid_planner, component: hybrid_planner, params: ../config/hybrid_planner.yaml,
     args: [--set, extend_obstacles_upward_m=0.5], restart: on-failure}
  - {name: ground_tracker, component: ground_tracker, params: ../config/ground_tracker.yaml,
     restart: on-failure}
  - {name: aerial_tracker, component: aerial_tracker, params: ../config/aerial_tracker.yaml,
     restart: on-failure}
  - {name: mode_manager, component: mode_manager, params: ../config/mode_manager.yaml,
     args: [--set, land_facing_ground_route_m=0.5], restart: on-failure}
  - {name: mission_monitor, component: mission_monitor, params: sim_monitor.yaml}
  # Sends the scenario's goals after 5 s; when all are reached it exits and the deployment stops.
  - {name: goal_sequencer, component: goal_sequencer, params: sim_goals.yaml, start_delay_s: 1.0,
     stop_all_on_exit: true}
