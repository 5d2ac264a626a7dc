# goal_sequencer of deploy/faults/air.yaml: scene 1's goal behind the wall, 3 s after start.
scenario_file: config/scenarios/scene1_block_wall.yaml
start_delay_s: 3.0
exit_when_done: true
# [s] the run goes on this long after the goal: a fault sent just before the goal still gets its
# restart or SIGCONT and its judged window (deadline_s 2 s after the fault) on ground truth.
exit_delay_s: 5.0
timeout_s: 120
