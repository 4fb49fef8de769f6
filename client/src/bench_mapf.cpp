// `mrmp bench mapf`: not written yet (placeholder until its issue lands).
#include <iostream>

#include "commands.h"

namespace mrmp::cli {

void add_bench_mapf(CLI::App& bench, int* exit_code) {
  auto* cmd = bench.add_subcommand("mapf", "(not built yet)");
  cmd->callback([exit_code] {
    std::cerr << "mrmp bench mapf: not built yet\n";
    *exit_code = 2;
  });
}

}  // namespace mrmp::cli
