# Integration tests of mrmpd and its clients over loopback DDS.
add_executable(mrmp_service_tests service_test.cpp persistence_test.cpp)
target_link_libraries(mrmp_service_tests PRIVATE mrmp_client mrmp_io GTest::gtest GTest::gtest_main)
target_compile_options(mrmp_service_tests PRIVATE ${MRMP_WARNINGS})
target_compile_definitions(mrmp_service_tests PRIVATE
  MRMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MRMP_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  MRMPD_PATH="$<TARGET_FILE:mrmpd>" MRMP_PATH="$<TARGET_FILE:mrmp>")
add_dependencies(mrmp_service_tests mrmpd mrmp)
gtest_discover_tests(mrmp_service_tests TEST_PREFIX "service." DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 LABELS service)
