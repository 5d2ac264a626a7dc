# A box dropped on the path during the mission (issue 15): open floor, one goal 10 m ahead; the
# map starts with nothing in it and a 0.6 m high box appears at t = 7 s (simulated, since the
# simulation started) 6.5 m ahead of the start, when the robot is about 3 m short of it (it
# starts moving at t = 3 s and crawls at up to 1 m/s). vehicle_sim's depth camera (0.3-3 m) must see it in time; the
# planner re-plans around or over it. A pre-built map of this scenario does not hold the box.
#
# Scenario YAML format: config/scenarios/README.md. appearing_boxes: like boxes, plus at_s.
name: appearing_box
description: >-
  12 m x 6 m open floor, start at the origin facing +x, goal 10 m ahead; a 0.6 x 1.6 x 0.6 m box
  appears across the straight path 6.5 m ahead at t = 7 s.
bounds:
  min_m: [-1.0, -3.0, 0.0]
  max_m: [11.0, 3.0, 3.0]
start:
  position_m: [0.0, 0.0, 0.0]
  yaw_rad: 0.0
goals_m:
  - [10.0, 0.0, 0.0]
appearing_boxes:
  - {at_s: 7.0, center_m: [6.5, 0.0, 0.3], size_m: [0.6, 1.6, 0.6]}
