workspace:
  name: arm-cell-6
  bounds: {min: [0, 0, 0], max: [6, 6, 1.5]}
  obstacles:
    []
robot_models:
  arm:
    kind: serial_chain
    geometry:
      - {shape: cylinder, radius: 0.15, length: 0.4, pose: {xyz: [0, 0, 0.2], rpy: [0, 0, 0]}}
    joints:
      - name: shoulder
        origin: {xyz: [0, 0, 0.5], rpy: [0, 0, 0]}
        axis: [0, 0, 1]
        limits: [-3.1, 3.1]
        max_velocity: 1
        link:
          - {shape: box, size: [1, 0.15, 0.15], pose: {xyz: [0.5, 0, 0], rpy: [0, 0, 0]}}
      - name: elbow
        origin: {xyz: [1, 0, 0], rpy: [0, 0, 0]}
        axis: [0, 0, 1]
        limits: [-2.5, 2.5]
        max_velocity: 1.5
        link:
          - {shape: box, size: [0.8, 0.12, 0.12], pose: {xyz: [0.4, 0, 0], rpy: [0, 0, 0]}}
agents:
  - {id: arm-0, model: arm, base: {xyz: [1.4, 3, 0], rpy: [0, 0, 0]}, start: [-0.56, 1.09], goal: [0.56, -1.09]}
  - {id: arm-1, model: arm, base: {xyz: [2.1999999999999993, 1.6143593539448986, 0], rpy: [0, 0, 1.0471975511965965]}, start: [-0.56, 1.09], goal: [0.56, -1.09]}
  - {id: arm-2, model: arm, base: {xyz: [3.799999999999999, 1.6143593539448975, 0], rpy: [0, 0, 2.094395102393195]}, start: [-0.56, 1.09], goal: [0.56, -1.09]}
  - {id: arm-3, model: arm, base: {xyz: [4.6, 2.9999999999999996, 0], rpy: [0, 0, -3.141592653589793]}, start: [-0.56, 1.09], goal: [0.56, -1.09]}
  - {id: arm-4, model: arm, base: {xyz: [3.8000000000000007, 4.385640646055101, 0], rpy: [0, 0, -2.0943951023931966]}, start: [-0.56, 1.09], goal: [0.56, -1.09]}
  - {id: arm-5, model: arm, base: {xyz: [2.199999999999999, 4.385640646055101, 0], rpy: [0, 0, -1.0471975511965965]}, start: [-0.56, 1.09], goal: [0.56, -1.09]}
planner:
  algorithm: composite-prm
  objective: sum_of_costs
  time_step: 0.1
  conflict_tree_limit: 16
  time_limit: 1000
  allow_wait: false
  seed: 7
  roadmap_samples: 200
  growth_samples: 200
  neighbors: 10
  suboptimality: 20
  low_level_suboptimality: 10
  certify_limit: 256
  improve_rounds: 1
  split_interval: 1000
  lazy_edges: false
  threads: 1
  portfolio: 1
