# libFuzzer targets (MRMP_FUZZ=ON; instrument.cmake instruments the libraries).
# See README.md: building, running, adding a target, triaging a crash.
#
# mrmp_add_fuzzer(<name> <source> [<more .cpp>...] <libraries>...) builds
# fuzz_<name> from <source> (which defines LLVMFuzzerTestOneInput) and any
# further .cpp files (e.g. a daemon source under test), linked with
# <libraries>, and registers <name> with run.sh, which seeds it from
# corpus/<name>/, uses dict/<name>.dict if there is one and replays
# regressions/<name>/.
add_custom_target(mrmp_fuzzers)
set_property(GLOBAL PROPERTY MRMP_FUZZ_TARGETS "")
function(mrmp_add_fuzzer name source)
  set(sources ${source})
  set(libraries "")
  foreach(arg IN LISTS ARGN)
    if(arg MATCHES "\\.(cpp|cc|c)$")
      list(APPEND sources ${arg})
    else()
      list(APPEND libraries ${arg})
    endif()
  endforeach()
  add_executable(fuzz_${name} ${sources})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${libraries})
  target_compile_options(fuzz_${name} PRIVATE ${MRMP_WARNINGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(mrmp_fuzzers fuzz_${name})
  set_property(GLOBAL APPEND PROPERTY MRMP_FUZZ_TARGETS ${name})
endfunction()

# (a) scenario YAML: mrmp::io::parse_scenario on an in-memory document.
mrmp_add_fuzzer(scenario scenario_fuzzer.cpp mrmp_io)
# (b) roadmap snapshot files: mrmp::store::decode_file and what the daemon
# does with a decoded snapshot (restore_prm, revalidate, list's figures).
mrmp_add_fuzzer(snapshot snapshot_fuzzer.cpp mrmp_store mrmp_store_proto mrmp_io)
# (c) plan memo files: mrmp::store::decode_plan_memo, then the memo and the validator.
mrmp_add_fuzzer(plan_memo plan_memo_fuzzer.cpp mrmp_store mrmp_store_proto mrmp_io)
# (d) plan JSON: mrmp::io::plan_from_json, then validate_plan (`mrmp validate`).
mrmp_add_fuzzer(plan_json plan_json_fuzzer.cpp mrmp_io)
# (e) a workspace sample as received from DDS: the daemon's intake
# (mrmp::server::parse_workspace_sample: ids, sizes, paths, revision, parse).
mrmp_add_fuzzer(workspace_bundle workspace_bundle_fuzzer.cpp mrmp_daemon)
# (f) the daemon's request resolver: check_request_ids, map_request, check_request.
mrmp_add_fuzzer(request request_fuzzer.cpp mrmp_daemon)

# Writes the snapshot and plan-memo seeds of corpus/ (see README.md).
add_executable(mrmp_fuzz_make_seeds make_seeds.cpp)
target_link_libraries(mrmp_fuzz_make_seeds PRIVATE mrmp_store mrmp_io)
target_compile_options(mrmp_fuzz_make_seeds PRIVATE ${MRMP_WARNINGS})

# run.sh reads the target names from here.
get_property(mrmp_fuzz_targets GLOBAL PROPERTY MRMP_FUZZ_TARGETS)
list(JOIN mrmp_fuzz_targets "\n" mrmp_fuzz_targets_lines)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${mrmp_fuzz_targets_lines}\n")
