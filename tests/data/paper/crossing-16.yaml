workspace:
  name: crossing-16
  bounds: {min: [0, 0, 0], max: [14.142135623730951, 14.142135623730951, 1]}
  obstacles:
    []
robot_models:
  box:
    kind: holonomic_2d
    geometry:
      - {shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25], rpy: [0, 0, 0]}}
    max_velocity: [1, 1]
agents:
  - {id: lr-0, model: box, start: [0.5, 1.5], goal: [13.642135623730951, 1.5]}
  - {id: lr-1, model: box, start: [0.5, 2.94887651767585], goal: [13.642135623730951, 2.94887651767585]}
  - {id: lr-2, model: box, start: [0.5, 4.3977530353517], goal: [13.642135623730951, 4.3977530353517]}
  - {id: lr-3, model: box, start: [0.5, 5.846629553027551], goal: [13.642135623730951, 5.846629553027551]}
  - {id: lr-4, model: box, start: [0.5, 7.295506070703401], goal: [13.642135623730951, 7.295506070703401]}
  - {id: lr-5, model: box, start: [0.5, 8.744382588379251], goal: [13.642135623730951, 8.744382588379251]}
  - {id: lr-6, model: box, start: [0.5, 10.193259106055102], goal: [13.642135623730951, 10.193259106055102]}
  - {id: lr-7, model: box, start: [0.5, 11.642135623730951], goal: [13.642135623730951, 11.642135623730951]}
  - {id: bt-0, model: box, start: [1.5, 0.5], goal: [1.5, 13.642135623730951]}
  - {id: bt-1, model: box, start: [2.94887651767585, 0.5], goal: [2.94887651767585, 13.642135623730951]}
  - {id: bt-2, model: box, start: [4.3977530353517, 0.5], goal: [4.3977530353517, 13.642135623730951]}
  - {id: bt-3, model: box, start: [5.846629553027551, 0.5], goal: [5.846629553027551, 13.642135623730951]}
  - {id: bt-4, model: box, start: [7.295506070703401, 0.5], goal: [7.295506070703401, 13.642135623730951]}
  - {id: bt-5, model: box, start: [8.744382588379251, 0.5], goal: [8.744382588379251, 13.642135623730951]}
  - {id: bt-6, model: box, start: [10.193259106055102, 0.5], goal: [10.193259106055102, 13.642135623730951]}
  - {id: bt-7, model: box, start: [11.642135623730951, 0.5], goal: [11.642135623730951, 13.642135623730951]}
planner:
  mode: exact
  algorithm: cbs-mp
  objective: sum_of_costs
  time_step: 0.1
  conflict_tree_limit: 64
  time_limit: 60
  allow_wait: false
  seed: 1
  lazy_edges: false
  threads: 1
  roadmap:
    samples: 200
    growth_samples: 200
    neighbors: 10
  experimental:
    certify_limit: 256
    portfolio: 1
