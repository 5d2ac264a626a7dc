# The demo (tools/demo): config/systems/sim.yaml on vehicle_sim's `nominal` vehicle profile
# (config/profiles/nominal.yaml: a real HyFCQ indoors with honest margins: crawl-map error, track
# slip, stiction, battery sag, ground effect, VIO drift, latency jitter, ...) drawn with a fixed
# seed, so every run draws the same vehicle: the full stack composed in one process on lockstep
# simulated time, on the paper's scene 1 (a block, then a wall): the robot crawls around the
# block, morphs, takes off, flies over the wall, lands, and crawls to the goal.
#   tools/netns-run build/bin/hyfcq run config/systems/demo.yaml
# The drawn vehicle is written to out/sim_scene1_profile.json. `hyfcq experiment wall` runs the
# same mission for seeds 1..20. Paths in parameter files are relative to the working directory
# (the repository root).
name: hyfcq_demo
executor: lockstep
rate: 0                  # as fast as the CPU allows; 1 = real time
duration_s: 240          # hard stop (simulated seconds); the goal sequencer ends the run earlier
components:
  - name: vehicle_sim
    plugin: vehicle_sim
    params: ../vehicle_sim.yaml
    set: {scenario_file: config/scenarios/scene1_block_wall.yaml, profile: nominal, seed: 1,
          profile_report_file: out/sim_scene1_profile.json}
  - name: actuator_bridge
    plugin: actuator_bridge
    params: ../actuator_bridge.yaml
  - name: mapper
    plugin: mapper
    params: ../mapper.yaml
    set: {scenario_file: config/scenarios/scene1_block_wall.yaml}
  - name: hybrid_planner
    plugin: hybrid_planner
    params: ../hybrid_planner.yaml
  - name: mode_manager
    plugin: mode_manager
    params: ../mode_manager.yaml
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
    params: {out_dir: out, prefix: sim_scene1, progress_period_s: 2.0}
