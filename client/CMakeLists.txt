# mrmp_client: the C++ client library (RobotClient, TeamClient) over mrmp_dds.
file(GLOB MRMP_CLIENT_LIB_SOURCES CONFIGURE_DEPENDS lib/src/*.cpp)
add_library(mrmp_client STATIC ${MRMP_CLIENT_LIB_SOURCES})
target_include_directories(mrmp_client PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/lib/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(mrmp_client PUBLIC mrmp_core mrmp_dds PRIVATE spdlog::spdlog)
target_compile_options(mrmp_client PRIVATE ${MRMP_WARNINGS})
set_target_properties(mrmp_client PROPERTIES EXPORT_NAME client)
install(DIRECTORY lib/include/ DESTINATION include COMPONENT dev)

# mrmp_cli_support: what the mrmp and mrmp-bench programs share: the top-level
# guard (cli_main) and the link to a daemon (daemon_link).
add_library(mrmp_cli_support STATIC src/cli_main.cpp src/daemon_link.cpp)
target_include_directories(mrmp_cli_support PUBLIC src)
target_link_libraries(mrmp_cli_support PUBLIC mrmp_client mrmp_io CLI11::CLI11 spdlog::spdlog)
target_compile_options(mrmp_cli_support PRIVATE ${MRMP_WARNINGS})

# The mrmp CLI: every other client/src/*.cpp.
file(GLOB MRMP_CLI_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(REMOVE_ITEM MRMP_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/cli_main.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/daemon_link.cpp)
add_executable(mrmp ${MRMP_CLI_SOURCES})
target_link_libraries(mrmp PRIVATE mrmp_cli_support mrmp_core mrmp_io mrmp_client mrmp_store)
target_compile_options(mrmp PRIVATE ${MRMP_WARNINGS})
install(TARGETS mrmp RUNTIME DESTINATION bin)

# mrmp-bench and its library (optional: -DMRMP_BUILD_BENCH=OFF builds the
# product without OMPL or Google Benchmark).
if(MRMP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
