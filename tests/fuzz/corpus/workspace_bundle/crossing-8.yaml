# Scenario I of the CBS-MP paper with 8 box robots: half cross left to right,
# half bottom to top, in an open square whose side grows with the team.
workspace:
  name: crossing-8
  bounds: {min: [0, 0, 0], max: [10.0, 10.0, 1]}
  obstacles: []

robot_models:
  box:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0]

agents:
  - {id: lr-0, model: box, start: [0.5, 1.5], goal: [9.5, 1.5]}
  - {id: lr-1, model: box, start: [0.5, 3.5], goal: [9.5, 3.5]}
  - {id: lr-2, model: box, start: [0.5, 5.5], goal: [9.5, 5.5]}
  - {id: lr-3, model: box, start: [0.5, 7.5], goal: [9.5, 7.5]}
  - {id: bt-0, model: box, start: [1.5, 0.5], goal: [1.5, 9.5]}
  - {id: bt-1, model: box, start: [3.5, 0.5], goal: [3.5, 9.5]}
  - {id: bt-2, model: box, start: [5.5, 0.5], goal: [5.5, 9.5]}
  - {id: bt-3, model: box, start: [7.5, 0.5], goal: [7.5, 9.5]}

planner:
  algorithm: cbs-mp
  conflict_tree_limit: 64
  time_limit: 120
  seed: 1
