# hostile: URDF: urdf-not-xml
workspace:
  name: hostile-cell
  bounds: {min: [0, 0, 0], max: [6, 6, 2]}
  obstacles: []
robot_models:
  arm:
    kind: serial_chain
    urdf: urdf/urdf-not-xml.urdf
    base_link: base_link
    tip_link: tool
agents:
  - {id: arm-1, model: arm, base: {xyz: [3, 3, 0.5]}, start: [0, 0], goal: [1.0, 0.5]}
planner:
  time_limit: 5
  seed: 1
