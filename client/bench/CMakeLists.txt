# mrmp_bench: what only the benchmarks use: the CBS-MP paper's scenario
# generators, the grid MAPF environment (CBS on 4-connected grids) and the
# MovingAI map and scenario reader.
file(GLOB MRMP_BENCH_LIB_SOURCES CONFIGURE_DEPENDS lib/src/*.cpp)
add_library(mrmp_bench STATIC ${MRMP_BENCH_LIB_SOURCES})
target_include_directories(mrmp_bench PUBLIC lib/include)
target_link_libraries(mrmp_bench PUBLIC mrmp_core)
target_compile_options(mrmp_bench PRIVATE ${MRMP_WARNINGS})

# mrmp-bench: every client/bench/src/*.cpp. `mrmp bench ...` runs it, so it
# is written beside mrmp in the build tree, as it is installed.
file(GLOB MRMP_BENCH_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_executable(mrmp-bench ${MRMP_BENCH_SOURCES})
target_link_libraries(mrmp-bench PRIVATE mrmp_bench mrmp_cli_support mrmp_core mrmp_io
  mrmp_client mrmp_store)
target_compile_options(mrmp-bench PRIVATE ${MRMP_WARNINGS})
set_target_properties(mrmp-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/client)
# OMPL: only `bench prm` uses it, as the baseline PRM. libompl.so alone: its
# config also lists Boost libraries and ODE, which the library links itself.
find_package(ompl REQUIRED)
target_include_directories(mrmp-bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
find_library(MRMP_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
target_link_libraries(mrmp-bench PRIVATE ${MRMP_OMPL_LIBRARY})
install(TARGETS mrmp-bench RUNTIME DESTINATION bin COMPONENT bench)
