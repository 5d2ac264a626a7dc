# goal_sequencer of deploy/faults/ground.yaml: the short ground goal of
# config/faults/scene1_ground_goal.yaml, 3 s after start (discovery), give up after 90 s.
scenario_file: config/faults/scene1_ground_goal.yaml
start_delay_s: 3.0
exit_when_done: true
timeout_s: 90
