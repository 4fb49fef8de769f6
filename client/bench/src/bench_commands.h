// The benchmarks of mrmp-bench, one file each (bench_<name>.cpp). Each adds
// its sub-command; the exit codes are the CLI's (client/src/commands.h).
#pragma once

#include <CLI/CLI.hpp>

namespace mrmp::cli {

void add_bench_mapf(CLI::App& bench, int* exit_code);
void add_bench_paper(CLI::App& bench, int* exit_code);
void add_bench_prm(CLI::App& bench, int* exit_code);
void add_bench_service(CLI::App& bench, int* exit_code);
void add_bench_soak(CLI::App& bench, int* exit_code);
void add_bench_warm(CLI::App& bench, int* exit_code);

}  // namespace mrmp::cli
