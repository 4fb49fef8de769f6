# `mrmp bench paper` end to end on the smallest Scenario I: one seed of each
# algorithm for two robots, then the files it promises. -DMRMP=... -DOUT=dir
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${MRMP} bench paper --scenario 1 --sizes 2 --seeds 1 --time-limit 10 --save-plans --out ${OUT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mrmp bench paper exited ${rc}")
endif()
foreach(f runs.csv summary.csv results.md ompl/scenario1-2.log)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "mrmp bench paper wrote no ${f}")
  endif()
endforeach()

# runs.csv: a header and one row per algorithm (one seed, one size).
file(STRINGS ${OUT}/runs.csv lines)
list(LENGTH lines n)
if(NOT n EQUAL 4)
  message(FATAL_ERROR "runs.csv has ${n} lines, expected a header and 3 runs")
endif()
list(GET lines 0 header)
if(NOT header MATCHES "^scenario,size,robots,algorithm,seed,status,.*,late,improve_s,portfolio_member,first_plan_s$")
  message(FATAL_ERROR "runs.csv header: ${header}")
endif()
foreach(alg cbs-mp decoupled-prm composite-prm)
  set(found FALSE)
  foreach(line ${lines})
    if(line MATCHES "^1,2,2,${alg},1,")
      set(found TRUE)
      # CBS-MP solves two crossing robots within seconds, and its plan validates.
      if(alg STREQUAL "cbs-mp" AND NOT line MATCHES "^1,2,2,cbs-mp,1,solved,,1,1,1,")
        message(FATAL_ERROR "CBS-MP did not solve and validate: ${line}")
      endif()
    endif()
  endforeach()
  if(NOT found)
    message(FATAL_ERROR "runs.csv has no row for ${alg}")
  endif()
endforeach()

# The OMPL log: the header ompl_benchmark_statistics.py parses, three planners.
file(READ ${OUT}/ompl/scenario1-2.log log)
foreach(expected "\nExperiment mrmp-paper-scenario1-robots2\n" "\n2 experiment properties\n"
        " seconds per run\n" "\n1 enum type\nstatus|" "\n3 planners\nCBS-MP\n" "\ntime REAL\n"
        "\nsolved BOOLEAN\n" "\n1 runs\n")
  string(FIND "${log}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "OMPL log lacks '${expected}'")
  endif()
endforeach()

# OMPL's ompl_benchmark_statistics reads the log into its database: every
# planner and all three runs (it stops at the first line it cannot parse).
if(OMPL_STATS)
  file(REMOVE ${OUT}/ompl.db)
  execute_process(COMMAND ${OMPL_STATS} ${OUT}/ompl/scenario1-2.log -d ${OUT}/ompl.db
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ompl_benchmark_statistics could not read the log (${rc}):\n${out}${err}")
  endif()
  execute_process(COMMAND python3 -c
                          "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); print(c.execute('select count(*) from runs').fetchone()[0], c.execute('select count(*) from plannerConfigs').fetchone()[0])"
                          ${OUT}/ompl.db
                  RESULT_VARIABLE rc OUTPUT_VARIABLE counts ERROR_VARIABLE err)
  string(STRIP "${counts}" counts)
  if(NOT rc EQUAL 0 OR NOT counts STREQUAL "3 3")
    message(FATAL_ERROR "OMPL database: runs and planners '${counts}', expected '3 3' ${err}")
  endif()
else()
  message(WARNING "ompl_benchmark_statistics not found (Debian ompl-demos): the OMPL log is checked by its header only")
endif()

# --save-plans: each solved run's scenario and plan, which `mrmp validate`
# (through tests/bench/validate_plans.sh) passes, one by one.
file(GLOB plans ${OUT}/plans/*.plan.json)
list(LENGTH plans n)
if(NOT n EQUAL 3)
  message(FATAL_ERROR "--save-plans wrote ${n} plans, expected 3: ${plans}")
endif()
execute_process(COMMAND bash ${VALIDATE_PLANS} ${OUT}/plans ${MRMP}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "mrmp validate: 3 passed, 0 failed, of 3 plans")
  message(FATAL_ERROR "validate_plans.sh (${rc}): ${out}${err}")
endif()
