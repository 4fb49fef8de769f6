# hostile: billion laughs as an agent's start
x0: &l0 [0.5]
x1: &l1 [*l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0]
x2: &l2 [*l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1]
x3: &l3 [*l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2]
x4: &l4 [*l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3]
x5: &l5 [*l4, *l4, *l4, *l4, *l4, *l4, *l4, *l4, *l4, *l4]
x6: &l6 [*l5, *l5, *l5, *l5, *l5, *l5, *l5, *l5, *l5, *l5]
x7: &l7 [*l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6]
x8: &l8 [*l7, *l7, *l7, *l7, *l7, *l7, *l7, *l7, *l7, *l7]
x9: &l9 [*l8, *l8, *l8, *l8, *l8, *l8, *l8, *l8, *l8, *l8]
workspace:
  name: hostile-bay
  bounds: {min: [0, 0, 0], max: [6, 4, 1]}
  obstacles:
    - {shape: box, size: [1, 1, 1], pose: {xyz: [3, 2, 0.5]}}
robot_models:
  shuttle:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0]
agents:
  - {id: shuttle-1, model: shuttle, start: *l9, goal: [5.5, 0.5]}
planner:
  time_limit: 5
  seed: 1
