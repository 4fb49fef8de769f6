# mrmp_store: crash-safe persistent PRM roadmap snapshots for the daemon's
# --state-dir. The on-disk schema is idl/roadmap.proto.
find_package(Protobuf 3 REQUIRED)

get_filename_component(MRMP_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../idl ABSOLUTE)

# The generated code is compiled without our warning flags (it is not ours to
# fix) and its headers are SYSTEM includes, so that -Werror applies to our code only.
add_library(mrmp_store_proto STATIC ${MRMP_IDL_DIR}/roadmap.proto ${MRMP_IDL_DIR}/plan_memo.proto)
protobuf_generate(TARGET mrmp_store_proto LANGUAGE cpp APPEND_PATH
  IMPORT_DIRS ${MRMP_IDL_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(mrmp_store_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(mrmp_store_proto PUBLIC protobuf::libprotobuf)
set_target_properties(mrmp_store_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB MRMP_STORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(mrmp_store STATIC ${MRMP_STORE_SOURCES})
target_include_directories(mrmp_store PUBLIC include)
# The protobuf types stay private: the public API is plain structs.
target_link_libraries(mrmp_store
  PUBLIC mrmp_core nlohmann_json::nlohmann_json spdlog::spdlog
  PRIVATE mrmp_store_proto)
target_compile_options(mrmp_store PRIVATE ${MRMP_WARNINGS})

if(MRMP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_executable(mrmp_store_tests tests/snapshot_store_test.cpp)
  target_link_libraries(mrmp_store_tests PRIVATE mrmp_store GTest::gtest GTest::gtest_main)
  target_compile_options(mrmp_store_tests PRIVATE ${MRMP_WARNINGS})
  include(GoogleTest)
  # MRMP_STORE_CRASH_KILLS sets how many times the crash test kills its writer (default 25).
  gtest_discover_tests(mrmp_store_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endif()
