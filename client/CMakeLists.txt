# The mrmp CLI. Every client/src/*.cpp but the library sources is a part of it.
file(GLOB MRMP_CLI_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_executable(mrmp ${MRMP_CLI_SOURCES})
target_include_directories(mrmp PRIVATE src)
target_link_libraries(mrmp PRIVATE mrmp_core mrmp_io CLI11::CLI11 spdlog::spdlog)
target_compile_options(mrmp PRIVATE ${MRMP_WARNINGS})
# OMPL: only `mrmp bench prm` uses it, as the baseline PRM.
target_include_directories(mrmp SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(mrmp PRIVATE ${OMPL_LIBRARIES})
install(TARGETS mrmp RUNTIME DESTINATION bin)
