# Scene 1 without a pre-built map (issue 15): the demo (config/systems/demo.yaml),
# but the mapper starts empty and vehicle_sim's depth camera (D435i-like, 0.3-3 m, 160 x 120 at
# 30 Hz) feeds it while the robot moves. Unknown space counts as free; when a new map makes the
# current trajectory collide, the planner re-plans the same request from a point on it and the
# mode manager follows the new route while tracking (a failed re-plan holds, then plans again;
# a crawler the planner finds boxed in takes off in place and plans from the air).
#   tools/netns-run build/bin/hyfcq run config/systems/explore_scene1.yaml
# Results per seed are in the README ("Exploring a scene without a map").
name: hyfcq_explore_scene1
executor: lockstep
rate: 0                  # as fast as the CPU allows; 1 = real time
duration_s: 240          # hard stop (simulated seconds); the goal sequencer ends the run earlier
components:
  - name: vehicle_sim
    plugin: vehicle_sim
    params: ../vehicle_sim.yaml
    set: {scenario_file: config/scenarios/scene1_block_wall.yaml, profile: nominal, seed: 1,
          camera_enabled: true, profile_report_file: out/explore_scene1_profile.json}
  - name: actuator_bridge
    plugin: actuator_bridge
    params: ../actuator_bridge.yaml
  - name: mapper
    plugin: mapper
    params: ../mapper.yaml
    # No obstacles at start; the planning region is scene 1's bounds. occupancy_threshold 0.7
    # instead of mapper.yaml's 0.8 (Fast-Planner's value): at 0.8 the planner routed through
    # the 0.3 m wall at z 0.3-0.5 m (seeds 4 and 7), so part of its face was still below the
    # threshold when the robot got there (not yet seen often enough). Chosen on seeds 1-10 of
    # this scene (0.5: 8/10, 0.7: 10/10, 0.8: 7/10); seeds 11-20 were run afterwards (README).
    # publish_rate_hz 30 (mapper.yaml: 2): a map message per camera frame, so a new obstacle
    # waits at most one frame (33 ms) for the planner.
    set: {scenario_file: "", bounds_min_m: [-1, -3, 0], bounds_max_m: [11, 3, 3],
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
    params: {scenario_file: config/scenarios/scene1_block_wall.yaml, start_delay_s: 3.0, timeout_s: 200}
  - name: mission_monitor
    plugin: mission_monitor
    params: {out_dir: out, prefix: explore_scene1, progress_period_s: 2.0}
