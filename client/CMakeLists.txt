# The mrmp CLI. Every client/src/*.cpp but the library sources is a part of it.
file(GLOB MRMP_CLI_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_executable(mrmp ${MRMP_CLI_SOURCES})
target_include_directories(mrmp PRIVATE src)
target_link_libraries(mrmp PRIVATE mrmp_core mrmp_io CLI11::CLI11 spdlog::spdlog)
target_compile_options(mrmp PRIVATE ${MRMP_WARNINGS})
# OMPL: only `mrmp bench prm` uses it, as the baseline PRM.
target_include_directories(mrmp SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
# libompl.so alone: its config also lists Boost libraries and ODE, which the
# shared library already links itself.
find_library(MRMP_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
target_link_libraries(mrmp PRIVATE ${MRMP_OMPL_LIBRARY})
install(TARGETS mrmp RUNTIME DESTINATION bin)
