workspace:
  name: crossing-32
  bounds: {min: [0, 0, 0], max: [20, 20, 1]}
  obstacles:
    []
robot_models:
  box:
    kind: holonomic_2d
    geometry:
      - {shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25], rpy: [0, 0, 0]}}
    max_velocity: [1, 1]
agents:
  - {id: lr-0, model: box, start: [0.5, 1.5], goal: [19.5, 1.5]}
  - {id: lr-1, model: box, start: [0.5, 2.5666666666666664], goal: [19.5, 2.5666666666666664]}
  - {id: lr-2, model: box, start: [0.5, 3.6333333333333333], goal: [19.5, 3.6333333333333333]}
  - {id: lr-3, model: box, start: [0.5, 4.7], goal: [19.5, 4.7]}
  - {id: lr-4, model: box, start: [0.5, 5.766666666666667], goal: [19.5, 5.766666666666667]}
  - {id: lr-5, model: box, start: [0.5, 6.833333333333333], goal: [19.5, 6.833333333333333]}
  - {id: lr-6, model: box, start: [0.5, 7.9], goal: [19.5, 7.9]}
  - {id: lr-7, model: box, start: [0.5, 8.966666666666667], goal: [19.5, 8.966666666666667]}
  - {id: lr-8, model: box, start: [0.5, 10.033333333333333], goal: [19.5, 10.033333333333333]}
  - {id: lr-9, model: box, start: [0.5, 11.1], goal: [19.5, 11.1]}
  - {id: lr-10, model: box, start: [0.5, 12.166666666666666], goal: [19.5, 12.166666666666666]}
  - {id: lr-11, model: box, start: [0.5, 13.233333333333333], goal: [19.5, 13.233333333333333]}
  - {id: lr-12, model: box, start: [0.5, 14.3], goal: [19.5, 14.3]}
  - {id: lr-13, model: box, start: [0.5, 15.366666666666667], goal: [19.5, 15.366666666666667]}
  - {id: lr-14, model: box, start: [0.5, 16.433333333333334], goal: [19.5, 16.433333333333334]}
  - {id: lr-15, model: box, start: [0.5, 17.5], goal: [19.5, 17.5]}
  - {id: bt-0, model: box, start: [1.5, 0.5], goal: [1.5, 19.5]}
  - {id: bt-1, model: box, start: [2.5666666666666664, 0.5], goal: [2.5666666666666664, 19.5]}
  - {id: bt-2, model: box, start: [3.6333333333333333, 0.5], goal: [3.6333333333333333, 19.5]}
  - {id: bt-3, model: box, start: [4.7, 0.5], goal: [4.7, 19.5]}
  - {id: bt-4, model: box, start: [5.766666666666667, 0.5], goal: [5.766666666666667, 19.5]}
  - {id: bt-5, model: box, start: [6.833333333333333, 0.5], goal: [6.833333333333333, 19.5]}
  - {id: bt-6, model: box, start: [7.9, 0.5], goal: [7.9, 19.5]}
  - {id: bt-7, model: box, start: [8.966666666666667, 0.5], goal: [8.966666666666667, 19.5]}
  - {id: bt-8, model: box, start: [10.033333333333333, 0.5], goal: [10.033333333333333, 19.5]}
  - {id: bt-9, model: box, start: [11.1, 0.5], goal: [11.1, 19.5]}
  - {id: bt-10, model: box, start: [12.166666666666666, 0.5], goal: [12.166666666666666, 19.5]}
  - {id: bt-11, model: box, start: [13.233333333333333, 0.5], goal: [13.233333333333333, 19.5]}
  - {id: bt-12, model: box, start: [14.3, 0.5], goal: [14.3, 19.5]}
  - {id: bt-13, model: box, start: [15.366666666666667, 0.5], goal: [15.366666666666667, 19.5]}
  - {id: bt-14, model: box, start: [16.433333333333334, 0.5], goal: [16.433333333333334, 19.5]}
  - {id: bt-15, model: box, start: [17.5, 0.5], goal: [17.5, 19.5]}
planner:
  algorithm: decoupled-prm
  objective: sum_of_costs
  time_step: 0.1
  conflict_tree_limit: 64
  time_limit: 60
  allow_wait: false
  seed: 2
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
