# hostile: a robot of radius 1e6
workspace:
  name: hostile-bay
  bounds: {min: [0, 0, 0], max: [6, 4, 1]}
  obstacles:
    - {shape: box, size: [1, 1, 1], pose: {xyz: [3, 2, 0.5]}}
robot_models:
  drone:
    kind: free_flyer
    geometry: [{shape: sphere, radius: 1e6}]
    max_velocity: [1.0, 1.0, 1.0, 2.0]
agents:
  - {id: drone-1, model: drone, start: [0.5, 0.5, 0.5, 0], goal: [5.5, 0.5, 0.5, 0]}
planner:
  time_limit: 5
  seed: 1
