# hostile: planner: improve_rounds: 1000000000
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
agents:
  - {id: shuttle-1, model: shuttle, start: [0.5, 0.5], goal: [5.5, 0.5]}
planner:
  mode: focal
  focal:
    improve_rounds: 1000000000
