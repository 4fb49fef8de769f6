workspace:
  name: crossing-8
  bounds: {min: [0, 0, 0], max: [10, 10, 1]}
  obstacles:
    []
robot_models:
  box:
    kind: holonomic_2d
    geometry:
      - {shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25], rpy: [0, 0, 0]}}
    max_velocity: [1, 1]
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
  algorithm: decoupled-prm
  objective: sum_of_costs
  time_step: 0.1
  conflict_tree_limit: 64
  time_limit: 60
  allow_wait: false
  seed: 3
  roadmap_samples: 200
  growth_samples: 200
  neighbors: 10
  suboptimality: 1.1
  low_level_suboptimality: 1.1
  certify_limit: 256
  improve_rounds: 1
  split_interval: 10
  lazy_edges: false
  threads: 1
