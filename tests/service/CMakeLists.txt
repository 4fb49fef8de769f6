# Integration tests of mrmpd and its clients over loopback DDS.
add_executable(mrmp_service_tests service_test.cpp persistence_test.cpp trust_test.cpp)
target_link_libraries(mrmp_service_tests PRIVATE mrmp_client mrmp_io GTest::gtest GTest::gtest_main)
target_compile_options(mrmp_service_tests PRIVATE ${MRMP_WARNINGS})
target_compile_definitions(mrmp_service_tests PRIVATE
  MRMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MRMP_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  MRMPD_PATH="$<TARGET_FILE:mrmpd>" MRMP_PATH="$<TARGET_FILE:mrmp>")
add_dependencies(mrmp_service_tests mrmpd mrmp)
gtest_discover_tests(mrmp_service_tests TEST_PREFIX "service." DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 LABELS service)

# DDS Security over loopback: identities from deploy/security/make-identities.sh,
# the loopback profile merged with deploy/cyclonedds-secure.xml. Its own main:
# the executable also runs as a probe and an intruder process.
add_executable(mrmp_security_tests security_test.cpp)
target_link_libraries(mrmp_security_tests PRIVATE mrmp_client mrmp_io GTest::gtest)
target_compile_options(mrmp_security_tests PRIVATE ${MRMP_WARNINGS})
target_compile_definitions(mrmp_security_tests PRIVATE
  MRMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MRMP_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  MRMPD_PATH="$<TARGET_FILE:mrmpd>" MRMP_PATH="$<TARGET_FILE:mrmp>")
add_dependencies(mrmp_security_tests mrmpd mrmp)
gtest_discover_tests(mrmp_security_tests TEST_PREFIX "service.security." DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120 LABELS "service;security")

# Issue 32: the hostile-input suite (tests/hostile/cases.tsv) through a live
# mrmpd over loopback DDS, one test (and one daemon) per class.
add_executable(mrmp_hostile_service_tests hostile_service_test.cpp)
target_link_libraries(mrmp_hostile_service_tests PRIVATE mrmp_client mrmp_io yaml-cpp
  GTest::gtest GTest::gtest_main)
target_compile_options(mrmp_hostile_service_tests PRIVATE ${MRMP_WARNINGS})
target_compile_definitions(mrmp_hostile_service_tests PRIVATE
  MRMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MRMP_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  MRMPD_PATH="$<TARGET_FILE:mrmpd>" MRMP_PATH="$<TARGET_FILE:mrmp>")
add_dependencies(mrmp_hostile_service_tests mrmpd mrmp)
gtest_discover_tests(mrmp_hostile_service_tests TEST_PREFIX "service.hostile." DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 900 LABELS "service;hostile")

# Issue 28: shards owning different workspaces (a DDS partition each), and one
# daemon's answer per request when two answer; several daemons per test.
add_executable(mrmp_shard_tests shard_test.cpp)
target_link_libraries(mrmp_shard_tests PRIVATE mrmp_client mrmp_io GTest::gtest GTest::gtest_main)
target_compile_options(mrmp_shard_tests PRIVATE ${MRMP_WARNINGS})
target_compile_definitions(mrmp_shard_tests PRIVATE
  MRMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MRMP_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  MRMPD_PATH="$<TARGET_FILE:mrmpd>" MRMP_PATH="$<TARGET_FILE:mrmp>")
add_dependencies(mrmp_shard_tests mrmpd mrmp)
gtest_discover_tests(mrmp_shard_tests TEST_PREFIX "service.shard." DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 LABELS service)
