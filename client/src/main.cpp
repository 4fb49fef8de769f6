#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"
#include "mrmp/client/dds.h"

int main(int argc, char** argv) {
  CLI::App app{"mrmp: multi-robot motion planning (CBS-MP) client"};
  app.require_subcommand(1);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
  int exit_code = 0;
  mrmp::cli::add_plan_command(app, &exit_code);
  mrmp::cli::add_validate_command(app, &exit_code);
  mrmp::cli::add_bench_command(app, &exit_code);
  mrmp::cli::add_service_commands(app, &exit_code);
  mrmp::cli::add_robot_command(app, &exit_code);
  mrmp::cli::add_roadmap_command(app, &exit_code);
  app.parse_complete_callback([&] { spdlog::set_level(spdlog::level::from_str(log_level)); });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const mrmp::dds::DdsError& e) {
    // E.g. a topic this identity may not write under DDS Security.
    spdlog::error("DDS: {}", e.what());
    std::fprintf(stderr, "mrmp: DDS: %s\n", e.what());
    return 3;
  }
  return exit_code;
}
