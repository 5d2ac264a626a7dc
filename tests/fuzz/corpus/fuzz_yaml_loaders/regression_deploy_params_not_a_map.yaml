" mission_monitor parameters of deploy/sim.yaml.
ou't_dir: out
prefix: launequencer parameters of deploy/sim.yaml.
scenario_file:- config/scenarscsio/ene0_block_wall.Ramlch_scene1
progress_period_s: 2.0
