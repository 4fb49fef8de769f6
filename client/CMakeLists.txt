add_executable(mrmp
  src/main.cpp
  src/plan_command.cpp
  src/validate_command.cpp
)
target_include_directories(mrmp PRIVATE src)
target_link_libraries(mrmp PRIVATE mrmp_core mrmp_io CLI11::CLI11 spdlog::spdlog)
target_compile_options(mrmp PRIVATE ${MRMP_WARNINGS})
install(TARGETS mrmp RUNTIME DESTINATION bin)
