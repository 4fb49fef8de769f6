# `mrmp bench mapf` end to end on one small MovingAI instance (empty-32-32,
# random-1, K = 5): solved and checked, a CSV row and the paths written; and a
# malformed map gives exit 2 naming the file and line.
# -DMRMP=<mrmp> -DDATA=<shared/data/mapf> -DWORK=<scratch dir>
if(NOT EXISTS ${DATA}/empty-32-32.map)
  message(FATAL_ERROR "no MovingAI data at ${DATA}")
endif()
execute_process(COMMAND ${MRMP} bench mapf --map ${DATA}/empty-32-32.map
                        --scen ${DATA}/empty-32-32-random-1.scen --agents 5 --time-limit 20
                        --csv ${WORK}/mapf_smoke.csv --paths ${WORK}/mapf_smoke.paths.txt
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mrmp bench mapf: expected exit 0, got ${rc}")
endif()
if(NOT out MATCHES "empty-32-32-random-1.scen +5 +yes +[0-9]+")
  message(FATAL_ERROR "mrmp bench mapf: the instance is not reported solved")
endif()
file(STRINGS ${WORK}/mapf_smoke.csv rows)
list(LENGTH rows n)
list(GET rows 1 row)
if(NOT n EQUAL 2 OR NOT row MATCHES "^empty-32-32.map,empty-32-32-random-1.scen,5,1,solved,[0-9]+,")
  message(FATAL_ERROR "mrmp bench mapf: unexpected CSV: ${rows}")
endif()
file(STRINGS ${WORK}/mapf_smoke.paths.txt agents REGEX "^agent [0-9]+:")
list(LENGTH agents n)
if(NOT n EQUAL 5)
  message(FATAL_ERROR "mrmp bench mapf: expected 5 paths, got ${n}")
endif()

file(WRITE ${WORK}/mapf_bad.map "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n")
execute_process(COMMAND ${MRMP} bench mapf --map ${WORK}/mapf_bad.map
                        --scen ${DATA}/empty-32-32-random-1.scen --agents 5
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 2 OR NOT err MATCHES "mapf_bad.map:6: unknown cell 'x'")
  message(FATAL_ERROR "malformed map: expected exit 2 and a message naming file and line, got ${rc}")
endif()
