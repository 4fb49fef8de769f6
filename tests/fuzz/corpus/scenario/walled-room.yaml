# A goal inside a walled room: four walls around (7, 7), so nothing gets in or
# out and boxed-out's request is infeasible, naming the agent. Shared by the
# unit test CbsMp.GoalInClosedRoomIsInfeasibleNamingTheAgent and the CLI test
# cli.bad_input (testsclibad_input.cmake).
workspace:
  name: rooms
  bounds: {min: [0, 0, 0], max: [10, 10, 1]}
  obstacles:
    - {shape: box, size: [3, 0.2, 1], pose: {xyz: [7, 5.6, 0.5]}}
    - {shape: box, size: [3, 0.2, 1], pose: {xyz: [7, 8.4, 0.5]}}
    - {shape: box, size: [0.2, 3, 1], pose: {xyz: [5.6, 7, 0.5]}}
    - {shape: box, size: [0.2, 3, 1], pose: {xyz: [8.4, 7, 0.5]}}
robot_models:
  box:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0]
agents:
  - {id: free-one, model: box, start: [1, 1], goal: [9, 1]}
  - {id: boxed-out, model: box, start: [1, 9], goal: [7, 7]}
planner: {time_limit: 30}
