# The CLI's exit codes on bad input: a malformed scenario gives 2 and one
# message naming file, line, field and problem; a goal no path reaches gives 1,
# the code and the agent; a plan with an injected violation gives 1 and names
# the violation.
file(WRITE ${WORK}/bad.yaml "workspace:
  name: w
  bounds: {min: [0, 0, 0], max: [4, 4, 1]}
robot_models:
  agv:
    kind: planar
    geometry: [{shape: box, size: [0.5, 0.5, 0.5]}]
    max_velocity: [1, 1, 1]
agents:
  - {id: a, model: agv, start: [1, 1], goal: [3, 3, 0]}
")
execute_process(COMMAND ${MRMP} plan ${WORK}/bad.yaml --local RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "malformed scenario: expected exit 2, got ${rc}")
endif()
if(NOT err MATCHES "bad.yaml:10: agents\\[0\\].start: expected 3 values")
  message(FATAL_ERROR "malformed scenario: message does not name file, line, field and problem")
endif()

# A goal inside a walled room: infeasible, naming the agent.
execute_process(COMMAND ${MRMP} plan ${DATA}/walled-room.yaml --local --no-progress RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 1 OR NOT "${out}${err}" MATCHES "planning infeasible \\[infeasible\\] \\(agent boxed-out\\)")
  message(FATAL_ERROR "walled-in goal: expected exit 1, the code and the agent, got ${rc}")
endif()

# A valid plan, then the same plan with one waypoint moved into the other robot's way.
execute_process(COMMAND ${MRMP} plan ${SCENARIO} --local --out ${WORK}/good.json RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mrmp plan failed on ${SCENARIO}")
endif()
file(READ ${WORK}/good.json plan)
# Start the first agent at the second agent's start: a collision at t = 0 and a start mismatch.
string(JSON q1 GET "${plan}" agents 1 waypoints 0 q)
string(JSON bad SET "${plan}" agents 0 waypoints 0 q "${q1}")
file(WRITE ${WORK}/bad.json "${bad}")
execute_process(COMMAND ${MRMP} validate ${SCENARIO} ${WORK}/bad.json RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 1 OR NOT out MATCHES "^VIOLATION start_mismatch")
  message(FATAL_ERROR "injected violation: expected exit 1 and a start_mismatch, got ${rc}")
endif()
