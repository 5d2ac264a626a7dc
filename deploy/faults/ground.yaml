# Fault-test deployment, ground only (issue 8): deploy/sim.yaml's processes on paper scene 1 with
# a short goal before the wall ([4.5, 0, 0], around the block: ~8 s of crawling), so a
# process-fault scenario of config/faults/process_ci.yaml finishes in ~20 s. Every stack
# process restarts on failure after 2 s (the hold is visible before the restart). Run by `hyfcq faults run` (or by hand:
#   tools/netns-run build/bin/hyfcq launch deploy/faults/ground.yaml).
stop_timeout_s: 5
processes:
  - {name: vehicle_sim, component: vehicle_sim, params: ../../config/vehicle_sim.yaml,
     args: [--set, scenario_file=config/scenarios/scene1_block_wall.yaml], restart: on-failure}
  - {name: actuator_bridge, component: actuator_bridge, params: ../../config/actuator_bridge.yaml,
     restart: on-failure, max_restarts: 3, restart_backoff_s: 2.0}
  - {name: mapper, component: mapper, params: ../../config/mapper.yaml, restart: on-failure, restart_backoff_s: 2.0,
     max_restarts: 3}
  - {name: hybrid_planner, component: hybrid_planner, params: ../../config/hybrid_planner.yaml,
     restart: on-failure, max_restarts: 3, restart_backoff_s: 2.0}
  - {name: ground_tracker, component: ground_tracker, params: ../../config/ground_tracker.yaml,
     restart: on-failure, max_restarts: 3, restart_backoff_s: 2.0}
  - {name: aerial_tracker, component: aerial_tracker, params: ../../config/aerial_tracker.yaml,
     restart: on-failure, max_restarts: 3, restart_backoff_s: 2.0}
  - {name: mode_manager, component: mode_manager, params: ../../config/mode_manager.yaml,
     restart: on-failure, max_restarts: 3, restart_backoff_s: 2.0}
  - {name: mission_monitor, component: mission_monitor, params: monitor.yaml}
  - {name: goal_sequencer, component: goal_sequencer, params: ground_goals.yaml,
     start_delay_s: 1.0, stop_all_on_exit: true}
