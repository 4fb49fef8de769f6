#include <CLI/CLI.hpp>
#include <string>

#include "cli_main.h"
#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"mrmp: multi-robot motion planning (CBS-MP) client"};
  app.require_subcommand(1);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
  int exit_code = 0;
  mrmp::cli::add_plan_command(app, &exit_code);
  mrmp::cli::add_validate_command(app, &exit_code);
  mrmp::cli::add_bench_forwarding(app, &exit_code, argc, argv);
  mrmp::cli::add_service_commands(app, &exit_code);
  mrmp::cli::add_robot_command(app, &exit_code);
  mrmp::cli::add_roadmap_command(app, &exit_code);
  return mrmp::cli::run_cli(app, argc, argv, "mrmp", log_level, exit_code);
}
