// Writes a Scenario as a scenario file (docs/formats.md "Scenario"), so that a
// scenario built in code (the paper's, in `mrmp bench paper`) can be planned,
// validated and shared with the command-line tools.
#pragma once

#include <string>

#include "mrmp/core/scenario.h"

namespace mrmp::io {

// The scenario as YAML that load_scenario reads back to the same problem:
// every number to the bit (17 significant digits), every planner option,
// serial chains with their joints inline (and their fixed base shapes under
// `geometry`), mesh files by absolute path. `source` is not written.
std::string scenario_to_yaml(const Scenario& scenario);

// scenario_to_yaml into `path`. Throws std::runtime_error when it cannot write.
void save_scenario(const Scenario& scenario, const std::string& path);

}  // namespace mrmp::io
