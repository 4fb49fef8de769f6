# Scenario II of the CBS-MP paper, small: four planar arms (URDF) around a
# shared centre, starting interlocked in a pinwheel (each forearm bent across
# the next arm's way). Every arm turns its shoulder a quarter turn and flips its
# elbow, which sweeps the forearms through the crowded middle.
workspace:
  name: four-arm-cell
  bounds: {min: [0, 0, 0], max: [6, 6, 1.5]}
  obstacles: []

robot_models:
  arm:
    kind: serial_chain
    urdf: urdf/planar_arm.urdf
    base_link: base_link
    tip_link: tool

agents:
  - {id: arm-west,  model: arm, base: {xyz: [1.4, 3.0, 0]},                          start: [0, 1.57], goal: [1.57, -1.57]}
  - {id: arm-south, model: arm, base: {xyz: [3.0, 1.4, 0], rpy: [0, 0, 1.5708]},     start: [0, 1.57], goal: [1.57, -1.57]}
  - {id: arm-east,  model: arm, base: {xyz: [4.6, 3.0, 0], rpy: [0, 0, 3.14159]},    start: [0, 1.57], goal: [1.57, -1.57]}
  - {id: arm-north, model: arm, base: {xyz: [3.0, 4.6, 0], rpy: [0, 0, -1.5708]},    start: [0, 1.57], goal: [1.57, -1.57]}

planner:
  conflict_tree_limit: 16
  time_limit: 60
  seed: 1
