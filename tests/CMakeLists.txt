find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)

# Every tests/unit/*_test.cpp is part of the one unit-test binary.
file(GLOB MRMP_UNIT_TEST_SOURCES CONFIGURE_DEPENDS unit/*_test.cpp)
add_executable(mrmp_unit_tests ${MRMP_UNIT_TEST_SOURCES})
target_link_libraries(mrmp_unit_tests PRIVATE mrmp_core mrmp_io GTest::gtest GTest::gtest_main rapidcheck)
target_compile_options(mrmp_unit_tests PRIVATE ${MRMP_WARNINGS})
target_compile_definitions(mrmp_unit_tests PRIVATE MRMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
# mrmpd and its clients over loopback DDS (real processes).
add_subdirectory(service)
# rapidcheck: fewer cases per property keep the suite (and its sanitizer run) within minutes.
gtest_discover_tests(mrmp_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT "RC_PARAMS=max_success=30")

# The bench library's tests (grid MAPF, the paper's scenario generators and
# their fixture files): tests/unit/bench.
if(MRMP_BUILD_BENCH)
  file(GLOB MRMP_BENCH_UNIT_TEST_SOURCES CONFIGURE_DEPENDS unit/bench/*_test.cpp)
  add_executable(mrmp_bench_unit_tests ${MRMP_BENCH_UNIT_TEST_SOURCES})
  target_include_directories(mrmp_bench_unit_tests PRIVATE unit)
  target_link_libraries(mrmp_bench_unit_tests PRIVATE mrmp_bench mrmp_core mrmp_io GTest::gtest
    GTest::gtest_main rapidcheck)
  target_compile_options(mrmp_bench_unit_tests PRIVATE ${MRMP_WARNINGS})
  target_compile_definitions(mrmp_bench_unit_tests PRIVATE MRMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(mrmp_bench_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300
    ENVIRONMENT "RC_PARAMS=max_success=30")
endif()

# The CLI end to end: plan every bundled example, then validate the plan.
foreach(example demo crossing-8 crossing-16 two-arms four-arms heterogeneous)
  add_test(NAME cli.plan_and_validate.${example}
    COMMAND ${CMAKE_COMMAND} -DMRMP=$<TARGET_FILE:mrmp> -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/${example}.yaml
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${example}.plan.json -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/plan_and_validate.cmake)
  set_tests_properties(cli.plan_and_validate.${example} PROPERTIES TIMEOUT 300)
endforeach()

if(MRMP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(mrmp_core_bench bench/core_bench.cpp)
  target_link_libraries(mrmp_core_bench PRIVATE mrmp_core mrmp_io benchmark::benchmark)
  target_compile_options(mrmp_core_bench PRIVATE ${MRMP_WARNINGS})
  target_compile_definitions(mrmp_core_bench PRIVATE MRMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Conflict detection: broadphase against brute force, 32 agents x 200 steps.
  add_executable(mrmp_conflict_bench bench/conflict_bench.cpp)
  target_link_libraries(mrmp_conflict_bench PRIVATE mrmp_core benchmark::benchmark)
  target_compile_options(mrmp_conflict_bench PRIVATE ${MRMP_WARNINGS})
endif()

add_test(NAME cli.bad_input
  COMMAND ${CMAKE_COMMAND} -DMRMP=$<TARGET_FILE:mrmp> -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/crossing-8.yaml
          -DWORK=${CMAKE_CURRENT_BINARY_DIR} -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.cmake)

add_test(NAME cli.planner_options
  COMMAND ${CMAKE_COMMAND} -DMRMP=$<TARGET_FILE:mrmp> -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/crossing-8.yaml
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/planner_options
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/planner_options.cmake)

# The benchmarks end to end (mrmp-bench, through `mrmp bench`).
if(MRMP_BUILD_BENCH)
  # `mrmp bench paper` end to end on the smallest size (CI smoke, seconds).
  # OMPL's own reader of benchmark logs (Debian ompl-demos, in deploy/install-deps.sh).
  find_program(MRMP_OMPL_BENCHMARK_STATISTICS ompl_benchmark_statistics)
  add_test(NAME cli.bench_paper_smoke
    COMMAND ${CMAKE_COMMAND} -DMRMP=$<TARGET_FILE:mrmp> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench-paper-smoke
            -DOMPL_STATS=${MRMP_OMPL_BENCHMARK_STATISTICS}
            -DVALIDATE_PLANS=${CMAKE_CURRENT_SOURCE_DIR}/bench/validate_plans.sh
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_paper_smoke.cmake)
  set_tests_properties(cli.bench_paper_smoke PROPERTIES TIMEOUT 120)

  # `mrmp bench mapf` on a MovingAI map (CI smoke): tests/data/mapf holds the
  # few MovingAI files the tests need.
  set(MRMP_MAPF_DATA "${PROJECT_SOURCE_DIR}/tests/data/mapf" CACHE PATH "MovingAI maps and scens")
  if(EXISTS "${MRMP_MAPF_DATA}/empty-32-32.map")
    add_test(NAME cli.mapf_smoke COMMAND ${CMAKE_COMMAND} -DMRMP=$<TARGET_FILE:mrmp> -DDATA=${MRMP_MAPF_DATA}
             -DWORK=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/mapf_smoke.cmake)
  endif()

  # `mrmp bench soak` in short (CI smoke): a real mrmpd over loopback DDS, one
  # SIGKILL and restart (docs/soak.md).
  add_test(NAME cli.bench_soak_smoke
    COMMAND ${CMAKE_COMMAND} -DMRMP=$<TARGET_FILE:mrmp> -DMRMPD=$<TARGET_FILE:mrmpd>
            -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench-soak-smoke
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_soak_smoke.cmake)
  set_tests_properties(cli.bench_soak_smoke PROPERTIES TIMEOUT 120 LABELS service)
endif()

# The hostile-input suite (tests/hostile/README.md, issue 32): crafted YAML,
# numbers, geometry, meshes, URDFs, plans and file types through the mrmp CLI,
# each under a 1 GiB address-space cap and its time_limit + 2 s. One test per
# class so that a failure names its class. Not in the sanitizer builds (the
# CLI is not built there, and ASan cannot run under an address-space cap).
if(NOT MRMP_SANITIZE AND NOT MRMP_TSAN)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  foreach(class yaml numbers geometry mesh urdf plan files cli)
    add_test(NAME hostile.${class}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile/run_hostile.py
              --mrmp $<TARGET_FILE:mrmp> --class ${class}
              --work ${CMAKE_CURRENT_BINARY_DIR}/hostile/${class})
    set_tests_properties(hostile.${class} PROPERTIES TIMEOUT 900 LABELS hostile)
  endforeach()
endif()

# The installed package: `cmake --install`, find_package(mrmp) from a project
# outside the tree, the installed mrmpd planning for it, and the .deb
# (tests/install/install_test.sh).
if(NOT MRMP_SANITIZE AND NOT MRMP_TSAN)
  add_test(NAME install.package
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-test)
  set_tests_properties(install.package PROPERTIES TIMEOUT 600 LABELS service RUN_SERIAL TRUE)
endif()
