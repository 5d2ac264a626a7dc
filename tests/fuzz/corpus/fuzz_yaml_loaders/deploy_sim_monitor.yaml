# mission_monitor parameters of deploy/sim.yaml.
out_dir: out
prefix: launch_scene1
progress_period_s: 2.0
