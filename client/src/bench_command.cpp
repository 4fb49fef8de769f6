// `mrmp bench ...`: the benchmark suite. Each benchmark is its own file
// (bench_<name>.cpp) and registers one sub-command here.
#include "commands.h"

namespace mrmp::cli {

// bench_soak.cpp (declared here: commands.h is shared).
void add_bench_soak(CLI::App& bench, int* exit_code);

void add_bench_command(CLI::App& app, int* exit_code) {
  auto* bench =
      app.add_subcommand("bench", "Run a benchmark; prints a table, can write CSV and plots");
  bench->require_subcommand(1);
  add_bench_mapf(*bench, exit_code);
  add_bench_paper(*bench, exit_code);
  add_bench_prm(*bench, exit_code);
  add_bench_service(*bench, exit_code);
  add_bench_soak(*bench, exit_code);
  add_bench_warm(*bench, exit_code);
}

}  // namespace mrmp::cli
