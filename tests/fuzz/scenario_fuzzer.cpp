// (a) The scenario loader: mrmp::io::parse_scenario on an in-memory YAML
// document, as a workspace document (agents optional, the daemon's
// `--workspace` and `mrmp/workspace`) and, when it has agents, as a scenario
// file (`mrmp plan`). Then what the tools do with a scenario they accepted:
// write it back (scenario_to_yaml, which must read back), build its
// collision world and checkers, and validate the straight start-to-goal plan.
//
// The base directory is an empty temporary folder and inputs with '/' or '\'
// are rejected, so that no mesh or URDF name can reach a file on the disk
// (without '/' no name leaves the empty folder; YAML spells '/' inside a
// scalar only as itself or through a '\' escape).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "fuzz_util.h"
#include "mrmp/core/collision.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/io/scenario_loader.h"
#include "mrmp/io/scenario_writer.h"

namespace {

using namespace mrmp;

// Builds every agent's checkers and checks its start, as planning would first.
void check_agents(const Scenario& sc) {
  auto world = std::make_shared<const CollisionWorld>(sc.workspace);
  world->min_obstacle_extent();
  for (const Agent& a : sc.agents) {
    const auto model = sc.robot_models.at(a.model);
    auto robot = std::make_shared<const MountedRobot>(model, a.base);
    ValidityChecker checker(world, robot);
    checker.check(a.start);
    checker.check(a.goal);
    default_motion_resolution(*model, *world);
  }
}

// The plan that drives every agent straight from start to goal in one second.
Plan straight_plan(const Scenario& sc) {
  Plan p;
  p.status = Status::kSolved;
  p.time_step = 0.1;
  for (const Agent& a : sc.agents) {
    AgentPath path;
    path.id = a.id;
    path.waypoints.push_back({0.0, a.start});
    path.waypoints.push_back({1.0, a.goal});
    p.agents.push_back(std::move(path));
  }
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (text.find_first_of("/\\") != std::string::npos) return -1;  // could name a file
  const std::string& dir = mrmp::fuzz::empty_dir();

  Scenario sc;
  try {
    sc = io::parse_scenario(text, "fuzz.yaml", dir, /*require_agents=*/false);
  } catch (const io::ScenarioError&) {
    return 0;
  }
  if (!sc.agents.empty()) {
    try {
      io::parse_scenario(text, "fuzz.yaml", dir, /*require_agents=*/true);
    } catch (const io::ScenarioError& e) {
      mrmp::fuzz::fail("a workspace document with agents is not a scenario", e.what());
    }
  }

  // What the writer writes must read back.
  const std::string yaml = io::scenario_to_yaml(sc);
  Scenario again;
  try {
    again = io::parse_scenario(yaml, "written.yaml", dir, /*require_agents=*/false);
  } catch (const io::ScenarioError& e) {
    mrmp::fuzz::fail("scenario_to_yaml wrote what parse_scenario refuses",
                     std::string(e.what()) + "\n--- written:\n" + yaml);
  }
  if (again.agents.size() != sc.agents.size() ||
      again.robot_models.size() != sc.robot_models.size() ||
      again.workspace.obstacles.size() != sc.workspace.obstacles.size())
    mrmp::fuzz::fail("scenario_to_yaml lost agents, models or obstacles", yaml);

  check_agents(sc);
  if (sc.agents.size() > 8) return 0;  // pairs x samples: keep an input within milliseconds
  try {
    validate_plan(sc, straight_plan(sc));
  } catch (const std::invalid_argument& e) {
    // The loader checked what validate_plan calls an inconsistent scenario.
    mrmp::fuzz::fail("validate_plan refuses a scenario the loader accepted", e.what());
  }
  return 0;
}
