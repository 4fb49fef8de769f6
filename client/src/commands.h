// Sub-commands of the mrmp CLI. Each returns the process exit code:
// 0 success, 1 a planning or validation outcome that is not success, 2 bad input.
#pragma once

#include <CLI/CLI.hpp>

namespace mrmp::cli {

void add_plan_command(CLI::App& app, int* exit_code);
void add_validate_command(CLI::App& app, int* exit_code);

}  // namespace mrmp::cli
