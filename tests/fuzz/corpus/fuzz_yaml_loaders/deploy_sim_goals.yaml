# goal_sequencer parameters of deploy/sim.yaml.
scenario_file: config/scenarios/scene1_block_wall.yaml
start_delay_s: 5.0
exit_when_done: true
timeout_s: 150
