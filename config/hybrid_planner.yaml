# hybrid_planner parameters (see `build/bin/hyfcq component describe hybrid_planner`).
variant: proposed            # proposed (the paper, crawl-limited ground search) | tabv (Zhang et al.)
max_velocity_mps: 1.0        # v_max (paper's hybrid experiments)
max_acceleration_mps2: 0.8   # a_max = u_max
z_threshold_m: 0.2           # ground/air height threshold [m]
input_resolution: 2          # r
alpha: 1                     # minimum forward input steps (u_x >= alpha/r u_max)
air_cost: 20.0               # g_air per airborne node
min_turning_radius_m: 0.5    # R_min of the crawler [m]
max_expansions: 30000        # deterministic search budget
max_wall_time_s: 0.0         # 0 = no wall-clock budget (lockstep runs stay deterministic)
clearance_m: 0.45            # optimizer clearance d0 [m]
robot_radius_m: 0.2          # ESDF inflation [m]
esdf_max_distance_m: 2.0     # ESDF truncation [m]
replan_check_period_s: 0.5   # check the current trajectory against new maps [s]
extend_obstacles_upward_m: 0.0  # exploration: unknown space up to this above a seen obstacle is occupied [m]; 0 = off (README, exploring)
