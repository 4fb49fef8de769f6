# Two planar arms (URDF) facing each other; both sweep through the shared middle.
workspace:
  name: two-arms-cell
  bounds: {min: [0, 0, 0], max: [6.4, 6, 1.5]}
  obstacles:
    - {shape: box, size: [0.6, 0.6, 0.3], pose: {xyz: [3.2, 5.2, 0.15]}}

robot_models:
  arm:
    kind: serial_chain
    urdf: planar_arm.urdf
    base_link: base_link
    tip_link: tool

agents:
  - {id: arm-left, model: arm, base: {xyz: [2.0, 3.0, 0]}, start: [1.57, 0], goal: [-1.57, 0]}
  - {id: arm-right, model: arm, base: {xyz: [4.4, 3.0, 0], rpy: [0, 0, 3.14159]}, start: [-1.57, 0], goal: [1.57, 0]}

planner:
  allow_wait: true
  time_limit: 60
  seed: 1
