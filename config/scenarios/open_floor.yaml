# Open floor without obstacles: ground tracking tests (circle r = 1.2 m, lemniscate
# 3.6 m x 1.4 m; paper Table II) and the lateral-goal planner comparison (paper Table III):
# the goal lies to the left of the robot's initial heading, so a planner ignoring the crawling
# yaw limit heads straight for it while a feasible one has to steer round.
#
# Scenario YAML format (config/scenarios/README.md has the full description). Unknown keys are
# an error. World frame ENU-like: x forward, y left, z up, ground plane z = 0. SI units.
#   name: string (required)          description: string
#   bounds: {min_m: [x,y,z], max_m: [x,y,z]}   map region; must contain every obstacle,
#                                               the start and the goals (required)
#   start: {position_m: [x,y,z], yaw_rad: r}    start pose on the ground (required)
#   goals_m: [[x,y,z], ...]                     goals, visited in order
#   boxes: - {min_m: [x,y,z], max_m: [x,y,z]}   axis-aligned box, or
#          - {center_m: [x,y,z], size_m: [sx,sy,sz]}
#   cylinders: - {center_xy_m: [x,y], radius_m: r, z_min_m: 0 (default), z_max_m: h}
#   generator: random_field  +  random_field: {...}   obstacles generated from a seed
name: open_floor
description: >-
  10 m x 10 m obstacle-free floor, start at the origin facing +x, one lateral goal 3 m to the
  left and 1.5 m ahead.
bounds:
  min_m: [-5.0, -5.0, 0.0]
  max_m: [5.0, 5.0, 3.0]
start:
  position_m: [0.0, 0.0, 0.0]
  yaw_rad: 0.0
goals_m:
  - [1.5, 3.0, 0.0]
