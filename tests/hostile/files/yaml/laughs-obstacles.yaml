# hostile: billion laughs as the obstacles
anchors:
  - &l0 [{shape: box, size: [0.1, 0.1, 0.1]}]
  - &l1 [*l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0]
  - &l2 [*l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1]
  - &l3 [*l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2]
  - &l4 [*l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3]
  - &l5 [*l4, *l4, *l4, *l4, *l4, *l4, *l4, *l4, *l4, *l4]
  - &l6 [*l5, *l5, *l5, *l5, *l5, *l5, *l5, *l5, *l5, *l5]
  - &l7 [*l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6]
  - &l8 [*l7, *l7, *l7, *l7, *l7, *l7, *l7, *l7, *l7, *l7]
  - &l9 [*l8, *l8, *l8, *l8, *l8, *l8, *l8, *l8, *l8, *l8]
workspace:
  name: hostile-bay
  bounds: {min: [0, 0, 0], max: [6, 4, 1]}
  obstacles: *l9
robot_models:
  shuttle:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0]
agents:
  - {id: shuttle-1, model: shuttle, start: [0.5, 0.5], goal: [5.5, 0.5]}
planner:
  time_limit: 5
  seed: 1
