# hostile: NaN joint limit
workspace:
  name: hostile-bay
  bounds: {min: [0, 0, 0], max: [6, 4, 1]}
  obstacles: []
robot_models:
  arm:
    kind: serial_chain
    joints:
      - {name: shoulder, origin: {xyz: [0, 0, 0.3]}, axis: [0, 0, 1], limits: [.nan, 3], max_velocity: 1.0,
         link: [{shape: box, size: [0.8, 0.1, 0.1], pose: {xyz: [0.4, 0, 0]}}]}
      - {name: elbow, origin: {xyz: [0.8, 0, 0]}, axis: [0, 0, 1], limits: [-2.5, 2.5], max_velocity: 1.0,
         link: [{shape: box, size: [0.6, 0.1, 0.1], pose: {xyz: [0.3, 0, 0]}}]}
agents:
  - {id: arm-1, model: arm, base: {xyz: [3, 2, 0]}, start: [0, 0], goal: [1.0, 0.5]}
planner:
  time_limit: 5
  seed: 1
