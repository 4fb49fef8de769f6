# The README's demo: a small mixed team in a small warehouse.
# Two shuttles swap sides, an AGV turns around a shelf, a drone flies over it.
workspace:
  name: demo-warehouse
  bounds: {min: [0, 0, 0], max: [10, 8, 3]}
  obstacles:
    - {shape: box, size: [1.0, 3.0, 1.5], pose: {xyz: [5, 4, 0.75]}}
    - {shape: cylinder, radius: 0.3, length: 3, pose: {xyz: [2.5, 6.5, 1.5]}}

robot_models:
  shuttle:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0]
  agv:
    kind: planar
    geometry: [{shape: box, size: [0.8, 0.5, 0.4], pose: {xyz: [0, 0, 0.2]}}]
    max_velocity: [1.0, 1.0, 1.5]
  drone:
    kind: free_flyer
    geometry: [{shape: sphere, radius: 0.3}]
    max_velocity: [1.5, 1.5, 1.0, 3.0]

agents:
  - {id: shuttle-1, model: shuttle, start: [1, 1], goal: [9, 7]}
  - {id: shuttle-2, model: shuttle, start: [9, 7], goal: [1, 1]}
  - {id: agv-1, model: agv, start: [1, 4, 0], goal: [9, 4, 3.14]}
  - {id: drone-1, model: drone, start: [1, 7, 2, 0], goal: [9, 1, 2.5, 1.57]}

planner:
  time_step: 0.1
  time_limit: 60
  seed: 1
