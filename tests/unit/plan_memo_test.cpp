// The plan memo: a repeated request on unchanged roadmaps is answered from the
// memo with the plan the search returns; any change to the request or the
// roadmaps, or a stored plan that no longer validates, means a new search.
#include "mrmp/core/plan_memo.h"

#include <gtest/gtest.h>

#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/decoupled_prm.h"
#include "mrmp/core/planner.h"
#include "mrmp/io/scenario_loader.h"
#include "test_util.h"

namespace mrmp {
namespace {

using test::example;
using test::expect_valid;

Plan plan_on(const Scenario& sc, RoadmapSet* set, bool reuse = true) {
  PlanContext ctx;
  ctx.roadmaps = set;
  ctx.reuse_plans = reuse;
  return plan_team(sc, ctx);
}

TEST(PlanMemo, RepeatIsTheSearchesPlanWithoutASearch) {
  const Scenario sc = io::load_scenario(example("crossing-8.yaml"));
  RoadmapSet set(sc.workspace);
  const Plan cold = plan_on(sc, &set);
  ASSERT_EQ(cold.status, Status::kSolved);
  EXPECT_FALSE(cold.stats.reused);
  EXPECT_GT(cold.stats.conflict_tree_nodes + cold.stats.low_level_expansions, 0);
  EXPECT_EQ(set.plans().size(), 1u);

  // The search again on the same roadmaps (memo off) and the memo's answer are
  // the same plan, as determinism promises.
  const Plan searched = plan_on(sc, &set, false);
  const Plan reused = plan_on(sc, &set);
  ASSERT_EQ(searched.status, Status::kSolved);
  ASSERT_EQ(reused.status, Status::kSolved);
  EXPECT_FALSE(searched.stats.reused);
  EXPECT_TRUE(reused.stats.reused);
  EXPECT_EQ(reused.stats.conflict_tree_nodes, 0);
  EXPECT_EQ(reused.stats.low_level_expansions, 0);
  EXPECT_EQ(reused.stats.roadmap_growths, 0);
  EXPECT_EQ(reused.lower_bound, cold.lower_bound);
  EXPECT_EQ(reused.stats.roadmap_vertices, searched.stats.roadmap_vertices);
  test::expect_same_paths(searched, reused);
  test::expect_same_paths(cold, reused);
  expect_valid(sc, reused);
}

TEST(PlanMemo, AnyChangeOfRequestOrRoadmapMeansANewSearch) {
  Scenario sc = io::load_scenario(example("demo.yaml"));
  RoadmapSet set(sc.workspace);
  ASSERT_EQ(plan_on(sc, &set).status, Status::kSolved);

  Scenario other_seed = sc;
  other_seed.planner.seed = sc.planner.seed + 1;
  const Plan p1 = plan_on(other_seed, &set);
  ASSERT_EQ(p1.status, Status::kSolved);
  EXPECT_FALSE(p1.stats.reused);

  Scenario other_goal = sc;  // every agent back from its goal to its start
  for (Agent& a : other_goal.agents) std::swap(a.start, a.goal);
  const Plan p2 = plan_on(other_goal, &set);
  ASSERT_EQ(p2.status, Status::kSolved);
  EXPECT_FALSE(p2.stats.reused);
  expect_valid(other_goal, p2);

  Scenario other_objective = sc;
  other_objective.planner.objective = Objective::kMakespan;
  EXPECT_FALSE(plan_on(other_objective, &set).stats.reused);

  Scenario decoupled = sc;
  decoupled.planner.algorithm = Algorithm::kDecoupledPrm;
  const Plan d = plan_on(decoupled, &set);
  EXPECT_FALSE(d.stats.reused);
  EXPECT_TRUE(plan_on(decoupled, &set).stats.reused);  // decoupled-prm uses the memo too

  Scenario other_split = sc;
  other_split.planner.split_interval = 40;
  EXPECT_FALSE(plan_on(other_split, &set).stats.reused);

  Scenario lazy = sc;
  lazy.planner.lazy_edges = true;
  EXPECT_FALSE(plan_on(lazy, &set).stats.reused);

  // A longer deadline is the same request.
  Scenario longer = sc;
  longer.planner.time_limit = sc.planner.time_limit * 2;
  EXPECT_TRUE(plan_on(longer, &set).stats.reused);
  // So is one on more threads: it plans the same (see CbsMpThreads).
  Scenario threads = sc;
  threads.planner.threads = 2;
  EXPECT_TRUE(plan_on(threads, &set).stats.reused);
  // A portfolio's answer may be another member's plan: another request.
  Scenario portfolio = sc;
  portfolio.planner.portfolio = 2;
  const Plan first = plan_on(portfolio, &set);
  EXPECT_FALSE(first.stats.reused);
  ASSERT_GE(first.stats.portfolio_member, 0);
  const Plan again = plan_on(portfolio, &set);
  EXPECT_TRUE(again.stats.reused);
  // The reused plan still says whose it is.
  EXPECT_EQ(again.stats.portfolio_member, first.stats.portfolio_member);

  // Grow a roadmap of the team: the stored plan no longer answers the request
  // (the search on the bigger roadmap may find a cheaper one).
  ASSERT_FALSE(set.roadmaps().empty());
  set.roadmaps().begin()->second->grow(50);
  const Plan grown = plan_on(sc, &set);
  ASSERT_EQ(grown.status, Status::kSolved);
  EXPECT_FALSE(grown.stats.reused);
  EXPECT_TRUE(plan_on(sc, &set).stats.reused);
}

TEST(PlanMemo, AStoredPlanThatNoLongerValidatesIsSearchedAgain) {
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  RoadmapSet set(sc.workspace);
  const Plan cold = plan_on(sc, &set);
  ASSERT_EQ(cold.status, Status::kSolved);
  auto entries = set.plans().entries();
  ASSERT_EQ(entries.size(), 1u);
  // Damage the stored plan: its first agent now ends off its goal.
  Plan damaged = entries[0].second;
  ASSERT_FALSE(damaged.agents.empty());
  damaged.agents[0].waypoints.back().q = damaged.agents[0].waypoints.front().q;
  set.plans().put(entries[0].first, damaged);

  const Plan again = plan_on(sc, &set);
  ASSERT_EQ(again.status, Status::kSolved);
  EXPECT_FALSE(again.stats.reused);
  test::expect_same_paths(cold, again);
  expect_valid(sc, again);
  // The search's plan replaced the damaged entry.
  EXPECT_TRUE(plan_on(sc, &set).stats.reused);
}

// Found by tests/fuzz (plan_memo target): validate_plan throws on a plan
// without a usable sampling step; reuse_plan let that out of the request
// instead of dropping the entry.
TEST(PlanMemo, AStoredPlanTheValidatorCannotSampleIsSearchedAgain) {
  const Scenario sc = io::load_scenario(example("crossing-8.yaml"));
  RoadmapSet set(sc.workspace);
  const Plan cold = plan_on(sc, &set);
  ASSERT_EQ(cold.status, Status::kSolved);
  auto entries = set.plans().entries();
  ASSERT_EQ(entries.size(), 1u);
  Plan damaged = entries[0].second;
  damaged.time_step = 0.0;
  set.plans().put(entries[0].first, damaged);

  const Plan again = plan_on(sc, &set);
  ASSERT_EQ(again.status, Status::kSolved);
  EXPECT_FALSE(again.stats.reused);
  test::expect_same_paths(cold, again);
  EXPECT_TRUE(plan_on(sc, &set).stats.reused);
}

TEST(PlanMemo, KeepsAtMostItsCapacityOldestOut) {
  PlanMemo memo(2);
  Plan p;
  p.status = Status::kSolved;
  p.cost = 1;
  memo.put(1, p);
  p.cost = 2;
  memo.put(2, p);
  const uint64_t r = memo.revision();
  p.cost = 3;
  memo.put(3, p);
  EXPECT_NE(memo.revision(), r);
  EXPECT_EQ(memo.size(), 2u);
  EXPECT_FALSE(memo.find(1));
  ASSERT_TRUE(memo.find(3));
  EXPECT_EQ(memo.find(3)->cost, 3);
  memo.put(2, p);  // replaces, and becomes the newest
  memo.put(4, p);
  EXPECT_FALSE(memo.find(3));
  EXPECT_TRUE(memo.find(2));
}

}  // namespace
}  // namespace mrmp
