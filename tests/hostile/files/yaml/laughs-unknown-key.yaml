# hostile: billion laughs under an unknown top-level key
lol0: &l0 [lol]
lol1: &l1 [*l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0]
lol2: &l2 [*l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1]
lol3: &l3 [*l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2]
lol4: &l4 [*l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3]
lol5: &l5 [*l4, *l4, *l4, *l4, *l4, *l4, *l4, *l4, *l4, *l4]
lol6: &l6 [*l5, *l5, *l5, *l5, *l5, *l5, *l5, *l5, *l5, *l5]
lol7: &l7 [*l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6]
lol8: &l8 [*l7, *l7, *l7, *l7, *l7, *l7, *l7, *l7, *l7, *l7]
lol9: &l9 [*l8, *l8, *l8, *l8, *l8, *l8, *l8, *l8, *l8, *l8]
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
  - {id: shuttle-1, model: shuttle, start: [0.5, 0.5], goal: [5.5, 0.5]}
planner:
  time_limit: 5
  seed: 1
