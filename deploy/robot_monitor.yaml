# mission_monitor parameters of deploy/robot.yaml.
out_dir: out
prefix: robot
progress_period_s: 2.0
