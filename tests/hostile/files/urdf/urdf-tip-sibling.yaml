# hostile: URDF: urdf-tip-sibling
workspace:
  name: hostile-cell
  bounds: {min: [0, 0, 0], max: [6, 6, 2]}
  obstacles: []
robot_models:
  arm:
    kind: serial_chain
    urdf: urdf/urdf-tip-sibling.urdf
    base_link: upper
    tip_link: side
agents:
  - {id: arm-1, model: arm, base: {xyz: [3, 3, 0.5]}, start: [0], goal: [1]}
planner:
  time_limit: 5
  seed: 1
