// planner.mode: anytime (query_anytime in cbs_mp/query.cpp): a focal plan
// first, then better plans and a rising bound. Every answer validates, its
// bound never exceeds its cost, and where the search ends before the
// deadline the plan is proven optimal on its roadmaps (cost = bound), at
// the cost the exact mode's certificate gives on the same final roadmaps.
#include <gtest/gtest.h>

#include "mrmp/core/cbs_mp.h"
#include "mrmp/io/scenario_loader.h"
#include "test_util.h"

namespace mrmp {
namespace {

using test::expect_valid;

Scenario anytime(const std::string& file, double time_limit) {
  Scenario sc = io::load_scenario(test::example(file));
  sc.planner.mode = PlannerMode::kAnytime;
  sc.planner.suboptimality = sc.planner.low_level_suboptimality = 1.0;
  sc.planner.time_limit = time_limit;
  return sc;
}

class AnytimeExamples : public ::testing::TestWithParam<std::string> {};

TEST_P(AnytimeExamples, ProvesItsPlanOptimalAndValid) {
  const Scenario sc = anytime(GetParam(), 120);
  CbsMpStats stats;
  const Plan plan = plan_cbs_mp(sc, nullptr, &stats);
  ASSERT_EQ(plan.status, Status::kSolved) << (plan.error ? plan.error->message : "");
  expect_valid(sc, plan);
  EXPECT_LE(plan.lower_bound, plan.cost + 1e-9);
  EXPECT_NEAR(plan.lower_bound, plan.cost, 1e-9) << "not proven within the time limit";
  EXPECT_GE(plan.stats.first_plan_s, 0.0);
  EXPECT_LE(plan.stats.first_plan_s, plan.stats.planning_time_s + 1e-9);
  // The same request again: the same plan.
  const Plan again = plan_cbs_mp(sc);
  EXPECT_NEAR(again.cost, plan.cost, 1e-9);
  test::expect_same_paths(plan, again);
}

INSTANTIATE_TEST_SUITE_P(Examples, AnytimeExamples,
                         ::testing::Values("demo.yaml", "crossing-8.yaml", "two-arms.yaml"),
                         [](const auto& param_info) {
                           return test::example_test_name(param_info.param);
                         });

// A gap: the search may stop as soon as cost <= (1 + gap) * bound.
TEST(AnytimeMode, AGapEndsTheSearchWithinIt) {
  Scenario sc = anytime("crossing-8.yaml", 120);
  sc.planner.gap = 0.5;
  const Plan plan = plan_cbs_mp(sc);
  ASSERT_EQ(plan.status, Status::kSolved);
  expect_valid(sc, plan);
  EXPECT_LE(plan.cost, 1.5 * plan.lower_bound + 1e-9);
}

// A larger team with a short deadline: whether or not the proof ends in
// time, the answer is a valid plan with a true bound.
TEST(AnytimeMode, CrossingSixteenIsSolvedWithABound) {
  const Scenario sc = anytime("crossing-16.yaml", 5);
  const Plan plan = plan_cbs_mp(sc);
  ASSERT_EQ(plan.status, Status::kSolved) << (plan.error ? plan.error->message : "");
  expect_valid(sc, plan);
  EXPECT_GT(plan.lower_bound, 0.0);
  EXPECT_LE(plan.lower_bound, plan.cost + 1e-9);
}

}  // namespace
}  // namespace mrmp
