# goal_sequencer of deploy/faults/air.yaml: scene 1's goal behind the wall, 3 s after start.
scenario_file: config/scenarios/scene1_block_wall.yaml
start_delay_s: 3.0
exit_when_done: true
timeout_s: 120
