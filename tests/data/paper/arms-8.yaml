workspace:
  name: arm-cell-8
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
  - {id: arm-0, model: arm, base: {xyz: [1.4, 3, 0], rpy: [0, 0, 0]}, start: [-0.63, 1.18], goal: [0.63, -1.18]}
  - {id: arm-1, model: arm, base: {xyz: [1.8686291501015238, 1.868629150101524, 0], rpy: [0, 0, 0.7853981633974492]}, start: [-0.63, 1.18], goal: [0.63, -1.18]}
  - {id: arm-2, model: arm, base: {xyz: [2.9999999999999996, 1.4, 0], rpy: [0, 0, 1.5707963267948966]}, start: [-0.63, 1.18], goal: [0.63, -1.18]}
  - {id: arm-3, model: arm, base: {xyz: [4.131370849898476, 1.8686291501015238, 0], rpy: [0, 0, 2.356194490192344]}, start: [-0.63, 1.18], goal: [0.63, -1.18]}
  - {id: arm-4, model: arm, base: {xyz: [4.6, 2.9999999999999996, 0], rpy: [0, 0, -3.141592653589793]}, start: [-0.63, 1.18], goal: [0.63, -1.18]}
  - {id: arm-5, model: arm, base: {xyz: [4.1313708498984765, 4.131370849898476, 0], rpy: [0, 0, -2.356194490192344]}, start: [-0.63, 1.18], goal: [0.63, -1.18]}
  - {id: arm-6, model: arm, base: {xyz: [3.0000000000000004, 4.6, 0], rpy: [0, 0, -1.5707963267948966]}, start: [-0.63, 1.18], goal: [0.63, -1.18]}
  - {id: arm-7, model: arm, base: {xyz: [1.8686291501015253, 4.131370849898477, 0], rpy: [0, 0, -0.7853981633974492]}, start: [-0.63, 1.18], goal: [0.63, -1.18]}
planner:
  mode: exact
  algorithm: cbs-mp
  objective: sum_of_costs
  time_step: 0.1
  conflict_tree_limit: 16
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
