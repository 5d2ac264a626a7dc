# goal_sequencer of deploy/faults/ground.yaml: the short ground goal of
# config/faults/scene1_ground_goal.yaml, 3 s after start (discovery), give up after 90 s.
scenario_file: config/faults/scene1_ground_goal.yaml
start_delay_s: 3.0
exit_when_done: true
# [s] the run goes on this long after the goal: a fault sent just before the goal still gets its
# restart or SIGCONT and its judged window (deadline_s 2 s after the fault) on ground truth.
exit_delay_s: 5.0
timeout_s: 90
