// Sub-commands of the mrmp CLI. Each returns the process exit code:
// 0 success, 1 a planning or validation outcome that is not success, 2 bad
// input, 3 no daemon answered (or a wait timed out), 4 the daemon was busy.
#pragma once

#include <CLI/CLI.hpp>

namespace mrmp::cli {

void add_plan_command(CLI::App& app, int* exit_code);
void add_validate_command(CLI::App& app, int* exit_code);
void add_bench_command(CLI::App& app, int* exit_code);
// status, health, watch, cancel, workspace apply: the daemon over DDS.
void add_service_commands(CLI::App& app, int* exit_code);
void add_robot_command(CLI::App& app, int* exit_code);
void add_roadmap_command(CLI::App& app, int* exit_code);

// Sub-commands of `mrmp bench`, one file each (bench_<name>.cpp).
void add_bench_mapf(CLI::App& bench, int* exit_code);
void add_bench_paper(CLI::App& bench, int* exit_code);
void add_bench_prm(CLI::App& bench, int* exit_code);
void add_bench_service(CLI::App& bench, int* exit_code);
void add_bench_warm(CLI::App& bench, int* exit_code);

}  // namespace mrmp::cli
