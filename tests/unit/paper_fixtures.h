// Three of the CBS-MP paper's scenarios as files (tests/data/paper), so that
// the planner's unit tests use them without the bench library that generates
// them. tests/unit/bench/paper_fixtures_test.cpp checks that each file is
// what its generator writes (MRMP_WRITE_FIXTURES=1 rewrites them).
#pragma once

#include <string>

#include "mrmp/core/scenario.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp::test {

inline std::string paper_fixture_path(const std::string& name) {
  return std::string(MRMP_SOURCE_DIR) + "/tests/data/paper/" + name + ".yaml";
}

// "arms-4", "arms-8" (Scenario II) or "crossing-16" (Scenario I).
inline Scenario paper_fixture(const std::string& name) {
  return io::load_scenario(paper_fixture_path(name));
}

}  // namespace mrmp::test
