# Parameters of the mapper component (simulation defaults). Full table with ranges and units:
#   build/bin/hyfcq component describe mapper
# File paths are passed through unchanged, so a relative path is relative to the WORKING
# DIRECTORY of the process (run from the repository root), not to this file.
#
# Pre-built map: map_file (.pcd obstacle points or .bt OctoMap) and/or scenario_file (the
# obstacle surfaces of a scenario YAML, so simulation needs no PCD). A missing, empty or
# corrupt file stops start-up with an error naming the file. Empty string = not used.
map_file: ""
scenario_file: config/scenarios/scene1_block_wall.yaml
scenario_point_spacing_m: 0.05   # surface sampling of scenario obstacles [m]

# Occupancy (Fast-Planner sdf_map defaults). A .bt map_file brings its own resolution.
resolution_m: 0.1                # leaf voxel edge [m]
bounds_min_m: []                 # planning region [x, y, z] [m]; [] = scenario bounds,
bounds_max_m: []                 #   else [-10, -10, 0] .. [10, 10, 3]
prob_hit: 0.65                   # P(occupied | endpoint hit)
prob_miss: 0.35                  # P(occupied | ray passed through)
clamp_min: 0.12
clamp_max: 0.90
occupancy_threshold: 0.80

# Live depth clouds (topic depth_points, world-frame points + sensor pose).
min_range_m: 0.5                 # closer points dropped (body, propellers) [m]
max_range_m: 4.5                 # farther points dropped; rays end here [m]
voxel_leaf_m: 0.1                # VoxelGrid down-sampling leaf [m]; 0 = off
# Floor returns (world z <= floor_height_m) clear space along their ray but mark no obstacle: the
# world frame's z = 0 is the floor the robot starts on. 0.1 m = one voxel; it covers 3 sigma of
# the floor's vertical depth noise at the camera's 3 m range seen from flight height (sigma =
# 0.01 z^2, vehicle_sim's D435i model). -1e4 = every return is an obstacle.
floor_height_m: 0.1
# A return's ray clears space only up to free_space_margin_m short of it (octomap: up to the
# return's voxel). A ray that meets a surface at a slant runs beside it for res / (2 sin angle)
# before its end: 0.29 m at 10 deg. Without it, the rays that grazed scene 2's 0.3 m thick
# dividing wall cleared most of its face voxels at 0.3-0.5 m height as the robot turned along it,
# and the planner flew through the wall. 0.3 m was chosen on scene 2, seeds 1-10 (0.2: the face
# still eroded; 0.3: 9/10 reached; 0.4: 6/10, thicker noise shells narrowed the gaps).
free_space_margin_m: 0.3
max_cloud_age_s: 0.5             # older clouds (stamp vs the node clock) are rejected [s]

# Output.
publish_rate_hz: 2.0             # map (topic map) at most this often, only when it changed [Hz]
viz_period_s: 2.0                # obstacle_cloud period, only when changed [s]; 0 = off
status_period_s: 1.0             # component_status period [s]
