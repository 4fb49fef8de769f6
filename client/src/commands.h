// Sub-commands of the mrmp CLI. Each returns the process exit code:
// 0 success, 1 a planning or validation outcome that is not success, 2 bad
// input, 3 no daemon answered (or a wait timed out), 4 the daemon was busy.
#pragma once

#include <CLI/CLI.hpp>

namespace mrmp::cli {

void add_plan_command(CLI::App& app, int* exit_code);
void add_validate_command(CLI::App& app, int* exit_code);
// `mrmp bench ...`: runs mrmp-bench, the benchmark program, when it is built.
void add_bench_forwarding(CLI::App& app, int* exit_code, int argc, char** argv);
// status, health, watch, cancel, workspace apply: the daemon over DDS.
void add_service_commands(CLI::App& app, int* exit_code);
void add_robot_command(CLI::App& app, int* exit_code);
void add_roadmap_command(CLI::App& app, int* exit_code);

}  // namespace mrmp::cli
