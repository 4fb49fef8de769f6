workspace:
  name: crossing-2
  bounds: {min: [0, 0, 0], max: [5, 5, 1]}
  obstacles:
    []
robot_models:
  box:
    kind: holonomic_2d
    geometry:
      - {shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25], rpy: [0, 0, 0]}}
    max_velocity: [1, 1]
agents:
  - {id: lr-0, model: box, start: [0.5, 1.5], goal: [4.5, 1.5]}
  - {id: bt-0, model: box, start: [1.5, 0.5], goal: [1.5, 4.5]}
planner:
  algorithm: composite-prm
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
