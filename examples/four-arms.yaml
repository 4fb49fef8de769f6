# Scenario II of the CBS-MP paper, small: four planar arms (URDF) around a
# shared centre, starting interlocked in a pinwheel: every forearm tip is within
# 0.2 m of the centre and every arm 5 to 10 cm from its neighbours (the start of
# `mrmp bench paper --scenario 2` at N = 4). Each arm must reach the mirrored
# pinwheel, so every forearm sweeps through the crowded middle, and moving all
# arms straight to their goals at once collides: the arms must take turns.
#
# CBS-MP solves it in focal mode: suboptimality 1.5 lets the tree expand, among
# the nodes within 1.5 times the smallest bound, the one with the fewest
# conflicts, and each split then constrains the pair's whole collision
# interval. The exact search (1.0), which splits one step at a time, is far
# slower here. The conflict-tree limit is the paper's 16. Timings:
# tests/bench/compare_algorithms.sh (docs/benchmarks.md).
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
  - {id: arm-west,  model: arm, base: {xyz: [1.4, 3.0, 0]},                          start: [-0.47, 0.95], goal: [0.47, -0.95]}
  - {id: arm-south, model: arm, base: {xyz: [3.0, 1.4, 0], rpy: [0, 0, 1.5708]},     start: [-0.47, 0.95], goal: [0.47, -0.95]}
  - {id: arm-east,  model: arm, base: {xyz: [4.6, 3.0, 0], rpy: [0, 0, 3.14159]},    start: [-0.47, 0.95], goal: [0.47, -0.95]}
  - {id: arm-north, model: arm, base: {xyz: [3.0, 4.6, 0], rpy: [0, 0, -1.5708]},    start: [-0.47, 0.95], goal: [0.47, -0.95]}

planner:
  conflict_tree_limit: 16
  mode: focal
  focal:
    suboptimality: 1.5
    low_level_suboptimality: 1  # exact A* per agent (by default it follows the bound)
  time_limit: 60
  seed: 1
