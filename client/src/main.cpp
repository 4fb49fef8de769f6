#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <new>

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
  } catch (const std::bad_alloc&) {
    // The top-level guard (issue 32): no exception ends in std::terminate.
    spdlog::error("out_of_memory: out of memory");
    std::fprintf(stderr, "mrmp: out_of_memory: out of memory\n");
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("internal_error: {}", e.what());
    std::fprintf(stderr, "mrmp: internal_error: %s\n", e.what());
    return 2;
  } catch (...) {
    spdlog::error("internal_error: unknown exception");
    std::fprintf(stderr, "mrmp: internal_error: unknown exception\n");
    return 2;
  }
  return exit_code;
}
