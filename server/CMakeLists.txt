# mrmpd: the planning daemon.
# mrmp_store: the crash-safe roadmap snapshot store (and its tests).
add_subdirectory(store)
file(GLOB MRMPD_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_executable(mrmpd ${MRMPD_SOURCES})
target_include_directories(mrmpd PRIVATE src)
target_link_libraries(mrmpd PRIVATE mrmp_core mrmp_io mrmp_client mrmp_store yaml-cpp CLI11::CLI11 spdlog::spdlog)
target_compile_options(mrmpd PRIVATE ${MRMP_WARNINGS})
install(TARGETS mrmpd RUNTIME DESTINATION bin)
