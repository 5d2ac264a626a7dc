# Seeded random field: low boxes (crawl around or fly over) and tall cylinders (go around).
# The loader calls generate_random_field with these options; the same seed always gives the
# same field. Layout: x in [0, size], y in [-size/2, size/2], start (1, 0, 0) facing +x, goal
# (size - 1, 0, 0), nothing within keep_clear_radius_m of start and goal; ceiling
# max(3 m, tall height + 0.5 m). Keys given here besides the generator (name, description,
# bounds, start, goals_m) override the generated ones; boxes / cylinders are added to them.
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
name: random_field
generator: random_field
random_field:
  seed: 42
  size_xy_m: 20.0
  low_obstacle_count: 25
  tall_obstacle_count: 15
  low_height_m: 0.5
  tall_height_m: 2.5
  keep_clear_radius_m: 1.0
