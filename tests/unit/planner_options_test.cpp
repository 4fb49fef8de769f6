// The option table's rules (planner_options.h) on their own: values over a
// base (a workspace's options), a change of mode, the low level's bound
// following the bound, refusals, and the request-time checks of a struct
// made in code.
#include "mrmp/core/planner_options.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "mrmp/core/request_limits.h"

namespace mrmp {
namespace {

PlannerOptions applied(const OptionValues& values, PlannerOptions base = {}) {
  auto e = apply_planner_options(values, &base);
  EXPECT_FALSE(e) << (e ? e->key + ": " + e->problem.message : "");
  return base;
}

std::string refused(const OptionValues& values, PlannerOptions base = {}) {
  auto e = apply_planner_options(values, &base);
  return e ? e->key + ": " + e->problem.message : "accepted";
}

TEST(PlannerOptions, EveryKeyIsUniqueAndEveryValueReadsBack) {
  std::set<std::string> keys;
  for (PlannerMode mode : {PlannerMode::kExact, PlannerMode::kFocal, PlannerMode::kAnytime}) {
    PlannerOptions o;
    o.mode = mode;
    if (mode == PlannerMode::kFocal) o.set_focal(1.3, 1.2);
    if (mode == PlannerMode::kAnytime) o.gap = 0.05;
    o.seed = 9223372036854775807ULL;
    o.time_step = 0.025;
    o.neighbors = 12;
    const OptionValues values = planner_option_values(o);
    for (const auto& [key, text] : values) keys.insert(key);
    // What the writer and a whole-scenario request carry reads back the same.
    const PlannerOptions back = applied(values);
    EXPECT_EQ(planner_option_values(back), values);
    EXPECT_FALSE(check_planner_options(back, RequestLimits{}));
  }
  EXPECT_EQ(keys.size(), planner_option_table().size());
}

TEST(PlannerOptions, AChangeOfModeResetsTheOtherModesOptions) {
  PlannerOptions workspace;
  workspace.set_focal(1.5);
  workspace.improve_rounds = 3;
  const PlannerOptions exact = applied({{"mode", "exact"}}, workspace);
  EXPECT_EQ(exact.mode, PlannerMode::kExact);
  EXPECT_EQ(exact.suboptimality, 1.0);
  EXPECT_EQ(exact.low_level_suboptimality, 1.0);
  EXPECT_EQ(exact.improve_rounds, PlannerOptions{}.improve_rounds);
  // No mode: the workspace's mode and bound stay.
  const PlannerOptions same = applied({{"time_limit", "5"}}, workspace);
  EXPECT_EQ(same.mode, PlannerMode::kFocal);
  EXPECT_EQ(same.suboptimality, 1.5);
  EXPECT_EQ(same.improve_rounds, 3);
  EXPECT_EQ(same.time_limit, 5.0);
  // Into focal mode: the default bound, the low level with it.
  const PlannerOptions focal = applied({{"mode", "focal"}});
  EXPECT_EQ(focal.suboptimality, kDefaultFocalBound);
  EXPECT_EQ(focal.low_level_suboptimality, kDefaultFocalBound);
}

TEST(PlannerOptions, TheLowLevelFollowsTheBoundUnlessGiven) {
  PlannerOptions workspace;
  workspace.set_focal(1.5, 1.1);
  EXPECT_EQ(applied({{"focal.suboptimality", "1.3"}}, workspace).low_level_suboptimality, 1.3);
  EXPECT_EQ(
      applied({{"focal.suboptimality", "1.3"}, {"focal.low_level_suboptimality", "1"}}, workspace)
          .low_level_suboptimality,
      1.0);
  EXPECT_EQ(applied({{"time_limit", "9"}}, workspace).low_level_suboptimality, 1.1);
}

TEST(PlannerOptions, RefusalsNameTheOptionAndWhy) {
  EXPECT_EQ(refused({{"focal.suboptimality", "1.2"}}),
            "focal.suboptimality: used only in focal mode (planner.mode is exact)");
  EXPECT_EQ(refused({{"mode", "focal"}, {"experimental.certify_limit", "3"}}),
            "experimental.certify_limit: used only in exact mode (planner.mode is focal)");
  EXPECT_EQ(refused({{"neighbors", "3"}}),
            "neighbors: unknown option: it moved to planner.roadmap.neighbors");
  EXPECT_EQ(refused({{"max_iterations", "3"}}), "max_iterations: unknown option");
  EXPECT_EQ(refused({{"time_limit", "3"}, {"time_limit", "4"}}), "time_limit: given twice");
  EXPECT_EQ(refused({{"time_limit", "0"}}), "time_limit: must be positive, got 0");
  EXPECT_EQ(refused({{"time_limit", ".nan"}}), "time_limit: must be finite, got NaN");
  EXPECT_EQ(refused({{"seed", "-1"}}), "seed: must be at least 0, got -1");
  EXPECT_EQ(refused({{"seed", "1e3"}}), "seed: expected a whole number, got '1e3'");
  EXPECT_EQ(refused({{"allow_wait", "yes please"}}),
            "allow_wait: expected true or false, got 'yes please'");
  EXPECT_EQ(refused({{"mode", "focal"}, {"focal.suboptimality", "1"}}),
            "focal.suboptimality: must be above 1, got 1 (w = 1 is planner.mode: exact)");
  EXPECT_EQ(refused({{"mode", "focal"},
                     {"focal.suboptimality", "1.1"},
                     {"focal.low_level_suboptimality", "1.2"}}),
            "focal.low_level_suboptimality: must be at most focal.suboptimality (1.1), got 1.2");
  // The codes a request gets.
  PlannerOptions o;
  EXPECT_EQ(apply_planner_options({{"algorithm", "rrt"}}, &o)->problem.code, "unknown_algorithm");
  EXPECT_EQ(apply_planner_options({{"objective", "speed"}}, &o)->problem.code, "unknown_objective");
  EXPECT_EQ(apply_planner_options({{"time_limit", "-1"}}, &o)->problem.code, "invalid_time_limit");
  EXPECT_EQ(apply_planner_options({{"threads", "0"}}, &o)->problem.code, "invalid_option");
}

// A struct made in code (the benchmarks, tests, a future client) meets the
// same invariants at check_request time: the mode and its bounds agree.
TEST(PlannerOptions, TheRequestChecksHoldTheModesInvariants) {
  const RequestLimits limits;
  PlannerOptions o;
  EXPECT_FALSE(check_planner_options(o, limits));
  o.suboptimality = 1.2;  // a bound without the mode
  auto e = check_planner_options(o, limits);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->problem.code, "invalid_option");
  EXPECT_NE(e->problem.message.find("used only in focal mode"), std::string::npos);
  o.mode = PlannerMode::kFocal;
  o.low_level_suboptimality = 1.2;
  EXPECT_FALSE(check_planner_options(o, limits));
  o.suboptimality = 1.0;  // the mode without a bound
  o.low_level_suboptimality = 1.0;
  ASSERT_TRUE(check_planner_options(o, limits));
  o.set_focal(1.2);
  o.roadmap_samples = limits.max_roadmap_samples + 1;
  e = check_planner_options(o, limits);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->key, "roadmap.samples");
}

}  // namespace
}  // namespace mrmp
