# mission_monitor parameters of the fault deployments (deploy/faults/*.yaml).
out_dir: out/faults
prefix: fault_run
progress_period_s: 5.0
