# `mrmp plan`'s planner-option flags go through the option table: a focal
# option in exact mode, an option of the old flat layout and a malformed
# --set are refused with exit 2 and a message naming the option; in focal
# mode the same option plans, and both modes' plans validate.
# -DMRMP=... -DSCENARIO=... -DWORK=...
file(MAKE_DIRECTORY ${WORK})

function(expect_refused label pattern)
  execute_process(COMMAND ${MRMP} plan ${SCENARIO} --local --no-progress ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${label}: ${err}")
  if(NOT rc EQUAL 2 OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${label}: expected exit 2 and '${pattern}', got ${rc}: ${err}")
  endif()
endfunction()

expect_refused("focal option in exact mode"
               "planner\\.focal\\.suboptimality: used only in focal mode \\(planner\\.mode is exact\\)"
               --set focal.suboptimality=1.2)
expect_refused("old flat key" "planner\\.suboptimality: unknown option: it moved to planner\\.focal\\.suboptimality"
               --set suboptimality=1.2)
expect_refused("malformed --set" "--set: expected KEY=VALUE" --set focal.suboptimality)
expect_refused("unknown mode" "planner\\.mode: unknown mode 'fast'" --mode fast)
expect_refused("bound below the low level's" "planner\\.focal\\.low_level_suboptimality: must be at most"
               --mode focal --set focal.suboptimality=1.1 --set focal.low_level_suboptimality=1.5)

foreach(mode exact focal)
  if(mode STREQUAL "focal")
    set(extra --set planner.focal.suboptimality=1.2)
  else()
    set(extra "")
  endif()
  execute_process(COMMAND ${MRMP} plan ${SCENARIO} --local --no-progress --mode ${mode} ${extra}
                          --out ${WORK}/${mode}.json
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${mode} mode: expected a plan, got ${rc}: ${out}${err}")
  endif()
  execute_process(COMMAND ${MRMP} validate ${SCENARIO} ${WORK}/${mode}.json RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${mode} mode: the plan does not validate: ${out}")
  endif()
  file(READ ${WORK}/${mode}.json plan)
  string(JSON cost_${mode} GET "${plan}" cost)
  string(JSON bound_${mode} GET "${plan}" lower_bound)
endforeach()
message("exact: cost ${cost_exact}, lower bound ${bound_exact}; focal (w = 1.2): cost ${cost_focal}")
