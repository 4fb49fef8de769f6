// `mrmp bench service`: not written yet (placeholder until its issue lands).
#include <iostream>

#include "commands.h"

namespace mrmp::cli {

void add_bench_service(CLI::App& bench, int* exit_code) {
  auto* cmd = bench.add_subcommand("service", "(not built yet)");
  cmd->callback([exit_code] {
    std::cerr << "mrmp bench service: not built yet\n";
    *exit_code = 2;
  });
}

}  // namespace mrmp::cli
