# Scene 2 of the paper (Sect. VI): the site is split into two channels by a wall along x, with
# blocks in both channels, and several goals in sequence. Goal 1 is at the far end of the left
# channel (crawl around the blocks), goal 2 is across the dividing wall (fly over it, 1.2 m),
# goal 3 is back at the near end of the right channel (crawl again). Dimensions are estimates.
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
name: scene2_channels
description: >-
  Two 3.85 m wide channels (y > 0 and y < 0) separated by a 0.3 m thick, 1.2 m high wall along
  the whole map length; 0.5-0.7 m high blocks in both channels leave gaps of at least 1 m.
bounds:
  min_m: [-1.0, -4.0, 0.0]
  max_m: [13.0, 4.0, 3.0]
start:
  position_m: [0.0, 2.0, 0.0]
  yaw_rad: 0.0
goals_m:
  - [11.5, 2.0, 0.0]    # far end of the left channel
  - [11.5, -2.0, 0.0]   # across the dividing wall
  - [0.0, -2.0, 0.0]    # back to the near end of the right channel
boxes:
  # Dividing wall along x (full length: no way around it on the ground).
  - {min_m: [-1.0, -0.15, 0.0], max_m: [13.0, 0.15, 1.2]}
  # Left channel (y in [0.15, 4.0]).
  - {center_m: [2.5, 2.0, 0.3], size_m: [0.6, 1.0, 0.6]}
  - {center_m: [4.5, 3.2, 0.25], size_m: [0.8, 1.2, 0.5]}
  - {center_m: [5.0, 1.0, 0.3], size_m: [0.6, 0.8, 0.6]}
  - {center_m: [7.5, 2.4, 0.35], size_m: [0.8, 1.0, 0.7]}
  - {center_m: [9.5, 1.0, 0.25], size_m: [0.6, 1.0, 0.5]}
  - {center_m: [9.8, 3.3, 0.3], size_m: [0.6, 1.0, 0.6]}
  # Right channel (y in [-4.0, -0.15]).
  - {center_m: [2.0, -1.2, 0.3], size_m: [0.6, 1.0, 0.6]}
  - {center_m: [3.5, -3.0, 0.25], size_m: [0.8, 1.2, 0.5]}
  - {center_m: [5.5, -2.0, 0.35], size_m: [0.8, 1.0, 0.7]}
  - {center_m: [8.0, -1.0, 0.3], size_m: [0.6, 0.8, 0.6]}
  - {center_m: [8.3, -3.2, 0.3], size_m: [0.6, 1.0, 0.6]}
  - {center_m: [10.0, -2.2, 0.25], size_m: [0.6, 1.0, 0.5]}
