# Paper scene 1 with a short ground goal before the wall (fault tests, deploy/faults/ground.yaml):
# the same block and wall as config/scenarios/scene1_block_wall.yaml; only the goal differs.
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
name: scene1_ground_goal
description: >-
  Block (0.8 m x 1.4 m x 0.8 m) ahead of the start, crawlable around on both sides, then a
  0.3 m thick, 1.2 m high wall across the whole map width; the goal is behind the wall.
bounds:
  min_m: [-1.0, -3.0, 0.0]
  max_m: [11.0, 3.0, 3.0]
start:
  position_m: [0.0, 0.0, 0.0]
  yaw_rad: 0.0
goals_m:
  - [4.5, 0.0, 0.0]
boxes:
  # The block: 2.3 m of free floor on either side (robot footprint 0.34 m x 0.26 m).
  - {min_m: [2.6, -0.7, 0.0], max_m: [3.4, 0.7, 0.8]}
  # The wall: spans y over the full bounds, so the only way past is over it.
  - {min_m: [6.0, -3.0, 0.0], max_m: [6.3, 3.0, 1.2]}
