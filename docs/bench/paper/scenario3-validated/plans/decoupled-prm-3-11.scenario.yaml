workspace:
  name: construction-site
  bounds: {min: [0, 0, 0], max: [10, 8, 4]}
  obstacles:
    - {shape: box, size: [0.6, 0.6, 1.2], pose: {xyz: [5, 4, 0.6], rpy: [0, 0, 0]}}
    - {shape: box, size: [1, 1, 2], pose: {xyz: [2, 5.5, 1], rpy: [0, 0, 0.5]}}
    - {shape: sphere, radius: 0.6, pose: {xyz: [8, 2, 2.5], rpy: [0, 0, 0]}}
robot_models:
  agv:
    kind: planar
    geometry:
      - {shape: box, size: [0.8, 0.6, 0.5], pose: {xyz: [0, 0, 0.25], rpy: [0, 0, 0]}}
    max_velocity: [1, 1, 1.5]
  crane:
    kind: serial_chain
    joints:
      - name: slew
        origin: {xyz: [0, 0, 1.4], rpy: [0, 0, 0]}
        axis: [0, 0, 1]
        limits: [-3.14, 3.14]
        max_velocity: 0.8
        link:
          - {shape: box, size: [2, 0.2, 0.2], pose: {xyz: [1, 0, 0], rpy: [0, 0, 0]}}
      - name: luff
        origin: {xyz: [2, 0, 0], rpy: [0, 0, 0]}
        axis: [0, 1, 0]
        limits: [-1.5, 1.5]
        max_velocity: 1
        link:
          - {shape: box, size: [0.2, 0.2, 1], pose: {xyz: [0, 0, -0.5], rpy: [0, 0, 0]}}
  drone:
    kind: free_flyer
    geometry:
      - {shape: sphere, radius: 0.3, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
    max_velocity: [2, 2, 1, 3]
agents:
  - {id: crane-1, model: crane, base: {xyz: [5, 4, 0], rpy: [0, 0, 0]}, start: [0, 0], goal: [2.5, 0.3]}
  - {id: agv-1, model: agv, start: [1, 1, 0], goal: [9, 7, 1.57]}
  - {id: drone-1, model: drone, start: [1, 7, 2.5, 0], goal: [9, 1, 1.2, 0]}
planner:
  algorithm: decoupled-prm
  objective: sum_of_costs
  time_step: 0.1
  conflict_tree_limit: 64
  time_limit: 60
  allow_wait: false
  seed: 11
  roadmap_samples: 200
  growth_samples: 200
  neighbors: 10
  suboptimality: 1
  low_level_suboptimality: 1
  certify_limit: 256
  improve_rounds: 1
  split_interval: 10
  lazy_edges: false
  threads: 1
