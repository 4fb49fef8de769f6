# hostile: a start yaw of 1e300
workspace:
  name: hostile-bay
  bounds: {min: [0, 0, 0], max: [6, 4, 1]}
  obstacles:
    - {shape: box, size: [1, 1, 1], pose: {xyz: [3, 2, 0.5]}}
robot_models:
  agv:
    kind: planar
    geometry: [{shape: box, size: [0.6, 0.4, 0.4], pose: {xyz: [0, 0, 0.2]}}]
    max_velocity: [1.0, 1.0, 1.5]
agents:
  - {id: agv-1, model: agv, start: [0.5, 0.5, 1e300], goal: [5.5, 0.5, 0]}
planner:
  time_limit: 5
  seed: 1
