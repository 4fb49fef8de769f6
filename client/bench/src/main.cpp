// mrmp-bench: the benchmarks (`mrmp bench ...` runs this program). Built only
// with -DMRMP_BUILD_BENCH=ON: it alone needs OMPL, Google Benchmark, the
// paper's scenario generators and the grid MAPF environment.
#include <CLI/CLI.hpp>
#include <string>

#include "bench_commands.h"
#include "cli_main.h"

int main(int argc, char** argv) {
  CLI::App app{"mrmp-bench: benchmarks of mrmp; each prints a table, can write CSV and plots"};
  app.require_subcommand(1);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
  int exit_code = 0;
  mrmp::cli::add_bench_mapf(app, &exit_code);
  mrmp::cli::add_bench_paper(app, &exit_code);
  mrmp::cli::add_bench_prm(app, &exit_code);
  mrmp::cli::add_bench_service(app, &exit_code);
  mrmp::cli::add_bench_soak(app, &exit_code);
  mrmp::cli::add_bench_warm(app, &exit_code);
  return mrmp::cli::run_cli(app, argc, argv, "mrmp-bench", log_level, exit_code);
}
