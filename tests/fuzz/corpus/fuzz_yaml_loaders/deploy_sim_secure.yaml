# deploy/sim.yaml with DDS-Security: every process authenticates with its own enclave (identity
# + permissions derived from the topics its component declares), discovery and every topic are
# encrypted, and only the permitted process may write a topic (e.g. only actuator_bridge writes
# fmu/in/*). The keystore is generated, never committed (out/ is ignored). From the repo root:
#   build/bin/hyfcq security init out/keystore
#   tools/netns-run build/bin/hyfcq security enclave out/keystore --deployment deploy/sim_secure.yaml
#   tools/netns-run build/bin/hyfcq launch deploy/sim_secure.yaml
# (`hyfcq launch --keystore DIR` overrides the keystore below.)
security: {keystore: ../out/keystore}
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
