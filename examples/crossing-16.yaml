# Scenario I of the CBS-MP paper with 16 box robots: half cross left to right,
# half bottom to top, in an open square whose side grows with the team.
workspace:
  name: crossing-16
  bounds: {min: [0, 0, 0], max: [18.0, 18.0, 1]}
  obstacles: []

robot_models:
  box:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0]

agents:
  - {id: lr-0, model: box, start: [0.5, 1.5], goal: [17.5, 1.5]}
  - {id: lr-1, model: box, start: [0.5, 3.5], goal: [17.5, 3.5]}
  - {id: lr-2, model: box, start: [0.5, 5.5], goal: [17.5, 5.5]}
  - {id: lr-3, model: box, start: [0.5, 7.5], goal: [17.5, 7.5]}
  - {id: lr-4, model: box, start: [0.5, 9.5], goal: [17.5, 9.5]}
  - {id: lr-5, model: box, start: [0.5, 11.5], goal: [17.5, 11.5]}
  - {id: lr-6, model: box, start: [0.5, 13.5], goal: [17.5, 13.5]}
  - {id: lr-7, model: box, start: [0.5, 15.5], goal: [17.5, 15.5]}
  - {id: bt-0, model: box, start: [1.5, 0.5], goal: [1.5, 17.5]}
  - {id: bt-1, model: box, start: [3.5, 0.5], goal: [3.5, 17.5]}
  - {id: bt-2, model: box, start: [5.5, 0.5], goal: [5.5, 17.5]}
  - {id: bt-3, model: box, start: [7.5, 0.5], goal: [7.5, 17.5]}
  - {id: bt-4, model: box, start: [9.5, 0.5], goal: [9.5, 17.5]}
  - {id: bt-5, model: box, start: [11.5, 0.5], goal: [11.5, 17.5]}
  - {id: bt-6, model: box, start: [13.5, 0.5], goal: [13.5, 17.5]}
  - {id: bt-7, model: box, start: [15.5, 0.5], goal: [15.5, 17.5]}

planner:
  algorithm: cbs-mp
  conflict_tree_limit: 64
  # A focal search within 2 % of the best open cost finds a plan where plain
  # cost-ordered CBS does not. Focal mode runs no certificate: the reported
  # lower bound is the agents' shortest arrivals alone (docs/design.md).
  mode: focal
  focal:
    suboptimality: 1.02
    low_level_suboptimality: 1  # exact A* per agent (by default it follows the bound)
  time_limit: 120
  seed: 1
