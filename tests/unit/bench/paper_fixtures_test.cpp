// tests/data/paper holds three paper scenarios for the planner's unit tests
// (paper_fixtures.h); each must be what its generator writes today.
// MRMP_WRITE_FIXTURES=1 writes them instead (after a change to a generator).
#include "paper_fixtures.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mrmp/bench/paper_scenarios.h"
#include "mrmp/io/scenario_writer.h"

namespace mrmp {
namespace {

TEST(PaperFixtures, EachFileIsWhatItsGeneratorWrites) {
  const std::vector<std::pair<std::string, std::function<Scenario()>>> fixtures = {
      {"arms-4", [] { return paper::arms(4); }},
      {"arms-8", [] { return paper::arms(8); }},
      {"crossing-16", [] { return paper::crossing(16); }},
  };
  const char* write = std::getenv("MRMP_WRITE_FIXTURES");
  for (const auto& [name, make] : fixtures) {
    SCOPED_TRACE(name);
    const std::string text = io::scenario_to_yaml(make());
    const std::string path = test::paper_fixture_path(name);
    if (write != nullptr && std::string(write) == "1") {
      std::ofstream(path) << text;
    }
    std::ifstream in(path);
    ASSERT_TRUE(in.good()) << path;
    std::stringstream file;
    file << in.rdbuf();
    EXPECT_EQ(file.str(), text) << path << " differs from its generator";
  }
}

}  // namespace
}  // namespace mrmp
