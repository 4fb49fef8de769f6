// The top-level of a CLI program (mrmp, mrmp-bench): parses, runs the chosen
// command and turns anything that escapes it into an exit code and a message,
// so that no exception ends in std::terminate (issue 32).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace mrmp::cli {

// `log_level` is applied once parsing is complete; `exit_code` is what the
// command set. Returns the process exit code (commands.h).
int run_cli(CLI::App& app, int argc, char** argv, const std::string& program,
            const std::string& log_level, const int& exit_code);

}  // namespace mrmp::cli
