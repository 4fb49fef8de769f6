// The scenario writer on the paper's scenarios: each reads back as the same
// problem, to the bit, and a written one plans the same.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "mrmp/bench/paper_scenarios.h"
#include "mrmp/core/cbs_mp.h"
#include "mrmp/io/scenario_loader.h"
#include "mrmp/io/scenario_writer.h"
#include "scenario_round_trip.h"
#include "test_util.h"

namespace mrmp::io {
namespace {

TEST(ScenarioWriter, EveryPaperScenarioReadsBackTheSame) {
  for (int n : {2, 8, 64}) test::expect_round_trip(paper::crossing(n));
  for (int n : {2, 4, 6, 8}) {
    Scenario sc = paper::arms(n);
    // Options off their defaults are written too.
    sc.planner.mode = PlannerMode::kFocal;
    sc.planner.suboptimality = 20;
    sc.planner.low_level_suboptimality = 10;
    sc.planner.split_interval = 1000;
    sc.planner.lazy_edges = true;
    sc.planner.threads = 2;
    sc.planner.portfolio = 3;
    sc.planner.allow_wait = true;
    sc.planner.seed = 12345678901234ULL;
    sc.planner.time_step = 0.1 / 3.0;
    test::expect_round_trip(sc);
  }
  test::expect_round_trip(paper::heterogeneous());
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

}  // namespace
}  // namespace mrmp::io
