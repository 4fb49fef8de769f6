# mrmpd: the planning daemon.
# mrmp_daemon: the daemon without its main(), so that tests and fuzz targets
# can drive its parts (workspace intake, request mapping, wire checks).
file(GLOB MRMPD_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(REMOVE_ITEM MRMPD_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
add_library(mrmp_daemon STATIC ${MRMPD_SOURCES})
target_include_directories(mrmp_daemon PUBLIC src)
target_link_libraries(mrmp_daemon PUBLIC mrmp_core mrmp_io mrmp_dds mrmp_store
  PRIVATE yaml-cpp spdlog::spdlog)
target_compile_options(mrmp_daemon PRIVATE ${MRMP_WARNINGS})
add_executable(mrmpd src/main.cpp)
target_link_libraries(mrmpd PRIVATE mrmp_daemon CLI11::CLI11 spdlog::spdlog)
target_compile_options(mrmpd PRIVATE ${MRMP_WARNINGS})
install(TARGETS mrmpd RUNTIME DESTINATION bin)
