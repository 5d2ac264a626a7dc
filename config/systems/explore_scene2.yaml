# Scene 2 (two channels, three goals; config/scenarios/scene2_channels.yaml) without a pre-built
# map: config/systems/explore_scene1.yaml on scene 2. The mapper's settings are explained there.
#   tools/netns-run build/bin/hyfcq run config/systems/explore_scene2.yaml
# Results per seed are in the README ("Exploring a scene without a map").
name: hyfcq_explore_scene2
executor: lockstep
rate: 0                  # as fast as the CPU allows; 1 = real time
duration_s: 240          # hard stop (simulated seconds); the goal sequencer ends the run earlier
components:
  - name: vehicle_sim
    plugin: vehicle_sim
    params: ../vehicle_sim.yaml
    set: {scenario_file: config/scenarios/scene2_channels.yaml, profile: nominal, seed: 1,
          camera_enabled: true, profile_report_file: out/explore_scene2_profile.json}
  - name: actuator_bridge
    plugin: actuator_bridge
    params: ../actuator_bridge.yaml
  - name: mapper
    plugin: mapper
    params: ../mapper.yaml
    # No obstacles at start; the planning region is scene 2's bounds.
    set: {scenario_file: "", bounds_min_m: [-1, -4, 0], bounds_max_m: [13, 4, 3],
          occupancy_threshold: 0.7, publish_rate_hz: 30}
  - name: hybrid_planner
    plugin: hybrid_planner
    params: ../hybrid_planner.yaml
    # Unknown space up to 0.5 m above a seen obstacle counts as occupied: a wall whose top the
    # camera has not seen yet is not flown through (README, "Exploring a scene without a map").
    set: {extend_obstacles_upward_m: 0.5}
  - name: mode_manager
    plugin: mode_manager
    params: ../mode_manager.yaml
    # Before the touchdown, turn to the ground route: the camera sees where the crawler goes.
    set: {land_facing_ground_route_m: 0.5}
  - name: ground_tracker
    plugin: ground_tracker
    params: ../ground_tracker.yaml
  - name: aerial_tracker
    plugin: aerial_tracker
    params: ../aerial_tracker.yaml
  - name: goal_sequencer
    plugin: goal_sequencer
    params: {scenario_file: config/scenarios/scene2_channels.yaml, start_delay_s: 3.0, timeout_s: 200}
  - name: mission_monitor
    plugin: mission_monitor
    params: {out_dir: out, prefix: explore_scene2, progress_period_s: 2.0}
