# Scenario III of the CBS-MP paper: a crane-like arm in the middle, a ground
# robot and an aerial robot crossing its space.
workspace:
  name: construction-site
  bounds: {min: [0, 0, 0], max: [10, 8, 4]}
  obstacles:
    - {shape: box, size: [0.6, 0.6, 1.2], pose: {xyz: [5, 4, 0.6]}}        # the crane's pedestal
    - {shape: box, size: [1.0, 1.0, 2.0], pose: {xyz: [2, 5.5, 1.0], rpy: [0, 0, 0.5]}}
    - {shape: sphere, radius: 0.6, pose: {xyz: [8, 2, 2.5]}}

robot_models:
  crane:
    kind: serial_chain
    joints:
      - origin: {xyz: [0, 0, 1.4]}
        axis: [0, 0, 1]
        limits: [-3.14, 3.14]
        max_velocity: 0.8
        link: [{shape: box, size: [2.0, 0.2, 0.2], pose: {xyz: [1.0, 0, 0]}}]
      - origin: {xyz: [2.0, 0, 0]}
        axis: [0, 1, 0]
        limits: [-1.5, 1.5]
        max_velocity: 1.0
        link: [{shape: box, size: [0.2, 0.2, 1.0], pose: {xyz: [0, 0, -0.5]}}]
  agv:
    kind: planar
    geometry: [{shape: box, size: [0.8, 0.6, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0, 1.5]
  drone:
    kind: free_flyer
    geometry: [{shape: sphere, radius: 0.3}]
    max_velocity: [2.0, 2.0, 1.0, 3.0]

agents:
  - {id: crane-1, model: crane, base: {xyz: [5, 4, 0]}, start: [0, 0], goal: [2.5, 0.3]}
  - {id: agv-1, model: agv, start: [1, 1, 0], goal: [9, 7, 1.57]}
  - {id: drone-1, model: drone, start: [1, 7, 2.5, 0], goal: [9, 1, 1.2, 0]}

planner:
  time_limit: 60
  seed: 1
