# hostile: a joint's limits given twice
workspace:
  name: hostile-bay
  bounds: {min: [0, 0, 0], max: [6, 6, 2]}
  obstacles: []
robot_models:
  arm:
    kind: serial_chain
    joints:
      - {axis: [0, 0, 1], limits: [-3, 3], limits: [3, -3], max_velocity: 1.0,
         link: [{shape: box, size: [0.4, 0.1, 0.1], pose: {xyz: [0.2, 0, 0]}}]}
agents:
  - {id: arm-1, model: arm, base: {xyz: [3, 3, 0.5]}, start: [0], goal: [1]}
planner:
  time_limit: 5
  seed: 1
