# hostile: a shuttle, an AGV and a drone (valid)
workspace:
  name: hostile-bay
  bounds: {min: [0, 0, 0], max: [6, 4, 1]}
  obstacles:
    - {shape: box, size: [1, 1, 1], pose: {xyz: [3, 2, 0.5]}}
robot_models:
  shuttle:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0]
  agv:
    kind: planar
    geometry: [{shape: box, size: [0.6, 0.4, 0.4], pose: {xyz: [0, 0, 0.2]}}]
    max_velocity: [1.0, 1.0, 1.5]
  drone:
    kind: free_flyer
    geometry: [{shape: sphere, radius: 0.2}]
    max_velocity: [1.0, 1.0, 1.0, 2.0]
agents:
  - {id: shuttle-1, model: shuttle, start: [0.5, 0.5], goal: [5.5, 0.5]}
  - {id: agv-1, model: agv, start: [0.5, 3.5, 0], goal: [5.5, 3.5, 3.1]}
  - {id: drone-1, model: drone, start: [2, 3.5, 0.7, 0], goal: [2, 0.5, 0.7, 1.5]}
planner:
  time_limit: 5
  seed: 1
