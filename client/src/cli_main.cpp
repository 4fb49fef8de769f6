#include "cli_main.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <new>

#include "mrmp/dds/dds.h"

namespace mrmp::cli {

int run_cli(CLI::App& app, int argc, char** argv, const std::string& program,
            const std::string& log_level, const int& exit_code) {
  app.parse_complete_callback([&] { spdlog::set_level(spdlog::level::from_str(log_level)); });
  const char* name = program.c_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const mrmp::dds::DdsError& e) {
    // E.g. a topic this identity may not write under DDS Security.
    spdlog::error("DDS: {}", e.what());
    std::fprintf(stderr, "%s: DDS: %s\n", name, e.what());
    return 3;
  } catch (const std::bad_alloc&) {
    spdlog::error("out_of_memory: out of memory");
    std::fprintf(stderr, "%s: out_of_memory: out of memory\n", name);
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("internal_error: {}", e.what());
    std::fprintf(stderr, "%s: internal_error: %s\n", name, e.what());
    return 2;
  } catch (...) {
    spdlog::error("internal_error: unknown exception");
    std::fprintf(stderr, "%s: internal_error: unknown exception\n", name);
    return 2;
  }
  return exit_code;
}

}  // namespace mrmp::cli
