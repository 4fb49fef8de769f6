workspace:
  name: fuzz-cell
  bounds: {min: [0, 0, 0], max: [10, 8, 3]}
  obstacles:
    - {shape: box, size: [1.0, 3.0, 1.5], pose: {xyz: [5, 4, 0.75]}}
    - {shape: cylinder, radius: 0.3, length: 3, pose: {xyz: [2.5, 6.5, 1.5]}}
    - {shape: sphere, radius: 0.5, pose: {xyz: [8, 2, 2]}}
robot_models:
  post:
    kind: serial_chain
    joints:
      - {origin: {xyz: [0, 0, 0.5]}, axis: [0, 0, 1], limits: [-3.14, 3.14], max_velocity: 1.0,
         link: [{shape: box, size: [1.0, 0.2, 0.2], pose: {xyz: [0.5, 0, 0]}}]}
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
  arm5:
    kind: serial_chain
    joints:
      - {origin: {xyz: [0, 0, 0.3]}, axis: [0, 0, 1], limits: [-3.14, 3.14], max_velocity: 1.0,
         link: [{shape: box, size: [0.6, 0.1, 0.1], pose: {xyz: [0.3, 0, 0]}}]}
      - {origin: {xyz: [0.6, 0, 0]}, axis: [0, 1, 0], limits: [-1.5, 1.5], max_velocity: 1.0,
         link: [{shape: box, size: [0.5, 0.1, 0.1], pose: {xyz: [0.25, 0, 0]}}]}
      - {origin: {xyz: [0.5, 0, 0]}, axis: [0, 1, 0], limits: [-1.5, 1.5], max_velocity: 1.0,
         link: [{shape: box, size: [0.4, 0.1, 0.1], pose: {xyz: [0.2, 0, 0]}}]}
      - {origin: {xyz: [0.4, 0, 0]}, axis: [0, 0, 1], limits: [-1.5, 1.5], max_velocity: 1.0,
         link: [{shape: sphere, radius: 0.05}]}
      - {origin: {xyz: [0, 0, 0]}, axis: [1, 0, 0], limits: [-1.5, 1.5], max_velocity: 1.0,
         link: [{shape: cylinder, radius: 0.05, length: 0.2, pose: {xyz: [0.1, 0, 0]}}]}
  arm6:
    kind: serial_chain
    joints:
      - {origin: {xyz: [0, 0, 0.3]}, axis: [0, 0, 1], limits: [-3.14, 3.14], max_velocity: 1.0,
         link: [{shape: box, size: [0.5, 0.1, 0.1], pose: {xyz: [0.25, 0, 0]}}]}
      - {origin: {xyz: [0.5, 0, 0]}, axis: [0, 1, 0], limits: [-1.5, 1.5], max_velocity: 1.0}
      - {origin: {xyz: [0, 0, 0]}, axis: [0, 0, 1], limits: [-1.5, 1.5], max_velocity: 1.0,
         link: [{shape: box, size: [0.4, 0.1, 0.1], pose: {xyz: [0.2, 0, 0]}}]}
      - {origin: {xyz: [0.4, 0, 0]}, axis: [0, 1, 0], limits: [-1.5, 1.5], max_velocity: 2.0}
      - {origin: {xyz: [0, 0, 0]}, axis: [1, 0, 0], limits: [-1.5, 1.5], max_velocity: 2.0}
      - {origin: {xyz: [0.1, 0, 0]}, axis: [0, 0, 1], limits: [-1.5, 1.5], max_velocity: 2.0,
         link: [{shape: sphere, radius: 0.05}]}
planner: {time_step: 0.1, seed: 1}
