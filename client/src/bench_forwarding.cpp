// `mrmp bench ...` runs mrmp-bench with the same arguments: the benchmarks
// (and OMPL, which only `bench prm` needs) live in that separate, optional
// program, so that the product CLI builds and runs without them.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.h"
#include "daemon_link.h"

namespace mrmp::cli {
namespace {

// mrmp-bench beside this executable (the build tree and `cmake --install`
// both put them in one directory), else from PATH.
std::string bench_program() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto beside = self.parent_path() / "mrmp-bench";
    if (::access(beside.c_str(), X_OK) == 0) return beside.string();
  }
  return "mrmp-bench";
}

int run_bench(int argc, char** argv) {
  // Everything after the word "bench" goes to mrmp-bench, options before it
  // too (e.g. --log-level), in their order.
  std::vector<std::string> args{"mrmp-bench"};
  bool seen = false;
  for (int i = 1; i < argc; ++i) {
    if (!seen && std::strcmp(argv[i], "bench") == 0) {
      seen = true;
      continue;
    }
    args.emplace_back(argv[i]);
  }
  std::vector<char*> c_args;
  for (auto& a : args) c_args.push_back(a.data());
  c_args.push_back(nullptr);
  const std::string program = bench_program();
  ::execvp(program.c_str(), c_args.data());
  std::fprintf(stderr,
               "mrmp: bench: cannot run %s (%s); the benchmarks are built with "
               "-DMRMP_BUILD_BENCH=ON\n",
               program.c_str(), std::strerror(errno));
  return kExitBadInput;
}

}  // namespace

void add_bench_forwarding(CLI::App& app, int* exit_code, int argc, char** argv) {
  auto* bench = app.add_subcommand("bench",
                                   "Run a benchmark (mrmp-bench): mapf, paper, prm, "
                                   "service, soak, warm; `mrmp bench --help` lists them");
  // Every argument, --help included, is mrmp-bench's to parse.
  bench->set_help_flag();
  bench->prefix_command();
  bench->callback([=] { *exit_code = run_bench(argc, argv); });
}

}  // namespace mrmp::cli
