// Unit tests of the scenario writer: every bundled example and every paper
// scenario reads back as the same problem, to the bit (the same signatures,
// configurations and planner options), and plans the same.
#include "mrmp/io/scenario_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/paper_scenarios.h"
#include "mrmp/core/signature.h"
#include "mrmp/io/scenario_loader.h"
#include "test_util.h"

namespace mrmp::io {
namespace {

void expect_same_options(const PlannerOptions& a, const PlannerOptions& b) {
  EXPECT_EQ(a.algorithm, b.algorithm);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ(a.time_step, b.time_step);
  EXPECT_EQ(a.conflict_tree_limit, b.conflict_tree_limit);
  EXPECT_EQ(a.time_limit, b.time_limit);
  EXPECT_EQ(a.allow_wait, b.allow_wait);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.roadmap_samples, b.roadmap_samples);
  EXPECT_EQ(a.growth_samples, b.growth_samples);
  EXPECT_EQ(a.neighbors, b.neighbors);
  EXPECT_EQ(a.suboptimality, b.suboptimality);
  EXPECT_EQ(a.low_level_suboptimality, b.low_level_suboptimality);
  EXPECT_EQ(a.certify_limit, b.certify_limit);
  EXPECT_EQ(a.improve_rounds, b.improve_rounds);
  EXPECT_EQ(a.split_interval, b.split_interval);
  EXPECT_EQ(a.lazy_edges, b.lazy_edges);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(a.portfolio, b.portfolio);
}

// Written, read back, and the same problem to the bit; written again, the
// same text.
void expect_round_trip(const Scenario& sc) {
  const std::string text = scenario_to_yaml(sc);
  Scenario back;
  ASSERT_NO_THROW(back = parse_scenario(text, "written.yaml", ".")) << text;
  EXPECT_EQ(back.workspace.name, sc.workspace.name);
  EXPECT_EQ(obstacles_signature(back.workspace), obstacles_signature(sc.workspace));
  ASSERT_EQ(back.robot_models.size(), sc.robot_models.size());
  ASSERT_EQ(back.agents.size(), sc.agents.size());
  for (size_t i = 0; i < sc.agents.size(); ++i) {
    const Agent& a = sc.agents[i];
    const Agent& b = back.agents[i];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.model, a.model);
    EXPECT_EQ(b.start, a.start) << a.id;
    EXPECT_EQ(b.goal, a.goal) << a.id;
    EXPECT_TRUE(b.base == a.base) << a.id;
    const RobotModel& ma = *sc.robot_models.at(a.model);
    const RobotModel& mb = *back.robot_models.at(b.model);
    EXPECT_EQ(model_signature(mb, b.base, back.planner.time_step),
              model_signature(ma, a.base, sc.planner.time_step))
        << a.model;
    EXPECT_EQ(mb.shapes().size(), ma.shapes().size()) << a.model;
  }
  expect_same_options(back.planner, sc.planner);
  EXPECT_EQ(scenario_to_yaml(back), text);
}

TEST(ScenarioWriter, EveryBundledExampleReadsBackTheSame) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::example(""))) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    expect_round_trip(load_scenario(entry.path().string()));
    ++files;
  }
  EXPECT_GE(files, 6);
}

TEST(ScenarioWriter, EveryPaperScenarioReadsBackTheSame) {
  for (int n : {2, 8, 64}) expect_round_trip(paper::crossing(n));
  for (int n : {2, 4, 6, 8}) {
    Scenario sc = paper::arms(n);
    // Options off their defaults are written too.
    sc.planner.suboptimality = 20;
    sc.planner.low_level_suboptimality = 10;
    sc.planner.split_interval = 1000;
    sc.planner.lazy_edges = true;
    sc.planner.threads = 2;
    sc.planner.portfolio = 3;
    sc.planner.allow_wait = true;
    sc.planner.seed = 12345678901234ULL;
    sc.planner.time_step = 0.1 / 3.0;
    expect_round_trip(sc);
  }
  expect_round_trip(paper::heterogeneous());
}

// The arm's pedestal is a fixed base shape: the written file keeps it under
// the chain's `geometry`, and the file plans exactly as the scenario does.
TEST(ScenarioWriter, AWrittenPaperScenarioPlansTheSame) {
  Scenario sc = paper::arms(2);
  sc.planner.seed = 3;
  sc.planner.time_limit = 30;
  const std::string dir = ::testing::TempDir() + "/mrmp-scenario-writer";
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/arms-2.yaml";
  save_scenario(sc, file);
  const Scenario back = load_scenario(file);
  const RobotModel& arm = *back.robot_models.at("arm");
  int base_shapes = 0;
  for (const AttachedShape& s : arm.shapes()) base_shapes += s.frame < 0 ? 1 : 0;
  EXPECT_EQ(base_shapes, 1);
  const Plan a = plan_cbs_mp(sc);
  const Plan b = plan_cbs_mp(back);
  test::expect_valid(back, b);
  test::expect_same_paths(a, b);
  EXPECT_EQ(a.cost, b.cost);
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
