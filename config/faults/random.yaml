# Randomized process-fault campaign (issue 8, reliability figures): not for CI. Each run is a
# real-time multi-process deployment (deploy/faults/*.yaml) with one SIGKILL or SIGSTOP/SIGCONT
# of a random stack process, sent a random delay after the mission first reaches a random state.
#   tools/netns-run build/bin/hyfcq faults run config/faults/random.yaml --runs 50 --seed 1
# Judged like config/faults/process_ci.yaml (components/cli/fault_judge.cpp); a safe state is
# required when the planner, the mode manager, the bridge or the active tracker is hit (the
# aerial tracker only if the vehicle is in the air at the fault: after a touchdown the crawl
# goes on without it).
name: random
out_dir: ../../out/faults
random:
  deployments:
    - {file: ../../deploy/faults/ground.yaml, states: [CRAWL_TRACKING]}
    - {file: ../../deploy/faults/air.yaml,
       states: [CRAWL_TRACKING, STOP_FOR_TAKEOFF, TAKEOFF, HOVER, FLY_TRACKING, LAND]}
  processes: [hybrid_planner, mode_manager, ground_tracker, aerial_tracker, actuator_bridge, mapper]
  signals: [KILL, STOP]
  delay_s: [0.0, 3.0]
  stop_duration_s: [0.3, 2.0]
  timeout_s: 120
  deadline_s: 2.0
  record: true
