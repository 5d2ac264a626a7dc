# Process faults through the launcher (issue 8, required behaviours 1-5 and 9), as real
# multi-process deployments in real time: `hyfcq faults run config/faults/process_ci.yaml`
# (inside tools/netns-run), one scenario with `--only NAME`. Each scenario is checked by
# tests/faults/process_fault_test.cpp. Deployments: deploy/faults/ground.yaml (short ground
# goal, ~20 s) and deploy/faults/air.yaml (paper scene 1, ~40 s). Signals go to the named
# process of the deployment when mission_status first shows `when_state` (+ delay_s); the
# launcher restarts a killed process after 2 s.
name: process_ci
out_dir: ../../out/faults
scenarios:
  - name: clean_ground
    deployment: ../../deploy/faults/ground.yaml
    timeout_s: 60

  # 1. Planner killed mid-mission: the mode manager sees planner_status liveliness lost (lease
  #    0.5 s) and holds; the launcher restarts the planner; the mission re-plans and completes.
  - name: planner_kill_ground
    deployment: ../../deploy/faults/ground.yaml
    timeout_s: 60
    hold: true
    deadline_s: 1.5
    faults: [{process: hybrid_planner, signal: KILL, when_state: CRAWL_TRACKING, delay_s: 3.0}]
  - name: planner_kill_air
    deployment: ../../deploy/faults/air.yaml
    timeout_s: 90
    hold: true
    deadline_s: 1.5
    faults: [{process: hybrid_planner, signal: KILL, when_state: FLY_TRACKING, delay_s: 2.0}]

  # 2. Mode manager killed: the trackers see their setpoints go stale and command safe outputs,
  #    the bridge's watchdog holds; after the restart the mode manager rebuilds its state
  #    (odometry, morph state, the latched goal) and continues.
  - name: mode_manager_kill_ground
    deployment: ../../deploy/faults/ground.yaml
    timeout_s: 60
    hold: true
    deadline_s: 1.5
    faults: [{process: mode_manager, signal: KILL, when_state: CRAWL_TRACKING, delay_s: 3.0}]

  # 3. The active tracker frozen (SIGSTOP) for 1.5 s: the bridge's watchdog acts; SIGCONT ->
  #    normal operation.
  - name: ground_tracker_freeze
    deployment: ../../deploy/faults/ground.yaml
    timeout_s: 60
    hold: true
    deadline_s: 1.0
    faults: [{process: ground_tracker, signal: STOP, when_state: CRAWL_TRACKING, delay_s: 3.0,
              duration_s: 1.5}]

  # 4. Actuator bridge killed in flight: vehicle_sim's offboard-loss failsafe holds; the
  #    restarted bridge re-handshakes and the mission continues.
  - name: bridge_kill_air
    deployment: ../../deploy/faults/air.yaml
    timeout_s: 90
    hold: true
    deadline_s: 1.5
    faults: [{process: actuator_bridge, signal: KILL, when_state: FLY_TRACKING, delay_s: 2.0}]

  # 5. Mapper killed: the planner keeps the last map (the mission goes on); the restarted
  #    mapper publishes its map again.
  #    Run on the air deployment (~40 s): on the short ground goal the mission twice ended
  #    before the restarted mapper (2 s backoff + start-up) had published (even when killed as
  #    crawling started); here the crawl to the wall, the flight and the landing follow the kill.
  - name: mapper_kill_crawling
    deployment: ../../deploy/faults/air.yaml
    timeout_s: 90
    faults: [{process: mapper, signal: KILL, when_state: CRAWL_TRACKING, delay_s: 0.0}]

  # 9. The recorder killed during a fault run: `hyfcq bag recover` repairs the file, which holds
  #    the run up to the kill.
  - name: recorder_kill
    deployment: ../../deploy/faults/ground.yaml
    timeout_s: 60
    faults: [{process: recorder, signal: KILL, when_state: CRAWL_TRACKING, delay_s: 4.0}]
