# mrmp_client: the C++ client library over Cyclone DDS (RAII wrappers of the C
# handles, topics and their QoS, RobotClient and TeamClient). The daemon uses
# the same wrappers and topics.
file(GLOB MRMP_CLIENT_LIB_SOURCES CONFIGURE_DEPENDS lib/src/*.cpp)
add_library(mrmp_client STATIC ${MRMP_CLIENT_LIB_SOURCES})
target_include_directories(mrmp_client PUBLIC lib/include)
target_link_libraries(mrmp_client PUBLIC mrmp_core mrmp_msg CycloneDDS::ddsc PRIVATE spdlog::spdlog)
target_compile_options(mrmp_client PRIVATE ${MRMP_WARNINGS})

# The mrmp CLI: every client/src/*.cpp.
file(GLOB MRMP_CLI_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_executable(mrmp ${MRMP_CLI_SOURCES})
target_include_directories(mrmp PRIVATE src)
target_link_libraries(mrmp PRIVATE mrmp_core mrmp_io mrmp_client mrmp_store CLI11::CLI11 spdlog::spdlog)
target_compile_options(mrmp PRIVATE ${MRMP_WARNINGS})
# OMPL: only `mrmp bench prm` uses it, as the baseline PRM.
target_include_directories(mrmp SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
# libompl.so alone: its config also lists Boost libraries and ODE, which the
# shared library already links itself.
find_library(MRMP_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
target_link_libraries(mrmp PRIVATE ${MRMP_OMPL_LIBRARY})
install(TARGETS mrmp RUNTIME DESTINATION bin)
