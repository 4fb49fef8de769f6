// Unit tests of the scenario writer: every bundled example reads back as the
// same problem, to the bit (the same signatures, configurations and planner
// options). The paper's scenarios: tests/unit/bench/paper_scenario_writer_test.cpp.
#include "mrmp/io/scenario_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/signature.h"
#include "mrmp/io/scenario_loader.h"
#include "scenario_round_trip.h"
#include "test_util.h"

namespace mrmp::io {
namespace {

TEST(ScenarioWriter, EveryBundledExampleReadsBackTheSame) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::example(""))) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    test::expect_round_trip(load_scenario(entry.path().string()));
    ++files;
  }
  EXPECT_GE(files, 6);
}

TEST(ScenarioWriter, AChainFromAUrdfTakesNoBaseGeometry) {
  const std::string text =
      "workspace: {name: w, bounds: {min: [0, 0, 0], max: [4, 4, 2]}}\n"
      "robot_models:\n"
      "  arm:\n"
      "    kind: serial_chain\n"
      "    urdf: planar_arm.urdf\n"
      "    base_link: base_link\n"
      "    tip_link: tool\n"
      "    geometry: [{shape: sphere, radius: 0.1}]\n"
      "agents: [{id: a, model: arm, base: {xyz: [2, 2, 0]}, start: [0, 0], goal: [1, 1]}]\n";
  try {
    parse_scenario(text, "inline.yaml", test::example("urdf"));
    FAIL() << "accepted geometry beside a URDF";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "robot_models.arm.geometry");
  }
}

}  // namespace
}  // namespace mrmp::io
