// CBS-MP and the baselines on bundled and random scenarios. Every plan goes
// through the independent validator.
#include "mrmp/core/cbs_mp.h"

#include <gtest/gtest.h>
#include <rapidcheck.h>

#include <atomic>
#include <numeric>

#include "mrmp/core/composite_prm.h"
#include "mrmp/core/decoupled_prm.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/core/planner.h"
#include "mrmp/io/plan_json.h"
#include "mrmp/io/scenario_loader.h"
#include "paper_fixtures.h"
#include "test_util.h"

namespace mrmp {
namespace {

using test::example;
using test::expect_valid;

class CbsMpExamples : public ::testing::TestWithParam<std::string> {};

TEST_P(CbsMpExamples, SolvesAndValidates) {
  const Scenario sc = io::load_scenario(example(GetParam()));
  ASSERT_EQ(sc.planner.algorithm, Algorithm::kCbsMp);
  CbsMpStats stats;
  const Plan plan = plan_cbs_mp(sc, nullptr, &stats);
  expect_valid(sc, plan);
  EXPECT_EQ(plan.algorithm, Algorithm::kCbsMp);
  // The certificate's bound: at most the cost, and at least each agent's own
  // shortest time on its own (no plan can beat that).
  EXPECT_LE(plan.lower_bound, plan.cost + 1e-9);
  double alone = 0;
  for (const Agent& a : sc.agents) {
    const RobotModel& m = *sc.robot_models.at(a.model);
    alone += std::ceil(m.motion_time(a.start, a.goal) / sc.planner.time_step - 1e-9) *
             sc.planner.time_step;
  }
  EXPECT_GE(plan.lower_bound + 1e-9, alone);
  EXPECT_GE(stats.ct_generated, stats.ct_expanded);
  EXPECT_GE(stats.low_level_calls, static_cast<long>(sc.agents.size()));
}

INSTANTIATE_TEST_SUITE_P(Examples, CbsMpExamples,
                         ::testing::Values("demo.yaml", "crossing-8.yaml", "crossing-16.yaml",
                                           "four-arms.yaml", "heterogeneous.yaml"),
                         [](const auto& param_info) {
                           return test::example_test_name(param_info.param);
                         });

// Lazy roadmaps (planner.lazy_edges): each walk a search finds has its
// unchecked edges checked before it is used. The plans validate, and in exact
// mode they cost what the eager roadmaps' plans cost: both are optimal on the
// same checked roadmap. Among obstacles some walks fail their checks and are
// found again.
class LazyEdgesExamples : public ::testing::TestWithParam<std::string> {};

TEST_P(LazyEdgesExamples, ValidAndInExactModeAsCheapAsEager) {
  Scenario sc = io::load_scenario(example(GetParam()));
  CbsMpStats eager_stats, lazy_stats;
  const Plan eager = plan_cbs_mp(sc, nullptr, &eager_stats);
  sc.planner.lazy_edges = true;
  const Plan lazy = plan_cbs_mp(sc, nullptr, &lazy_stats);
  expect_valid(sc, lazy);
  ASSERT_EQ(eager.status, Status::kSolved);
  EXPECT_EQ(eager_stats.lazy_replans, 0);
  if (sc.planner.suboptimality == 1.0) {
    EXPECT_NEAR(lazy.cost, eager.cost, 1e-9);
    EXPECT_NEAR(lazy.lower_bound, eager.lower_bound, 1e-9);
  }
  // The same request again: the same plan (the walks' checks are deterministic).
  test::expect_same_paths(lazy, plan_cbs_mp(sc));
  // Team::prepare checks one walk from start to goal per agent; in the demo's
  // warehouse the low level's walks still meet edges that fail.
  if (GetParam() == "demo.yaml") {
    EXPECT_GT(lazy_stats.lazy_replans, 0) << "no walk failed a check among the obstacles";
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, LazyEdgesExamples,
                         ::testing::Values("demo.yaml", "crossing-8.yaml", "four-arms.yaml",
                                           "heterogeneous.yaml", "two-arms.yaml"),
                         [](const auto& param_info) {
                           return test::example_test_name(param_info.param);
                         });

// DecoupledPRM and CompositePRM take the option too: DecoupledPRM's walks
// are checked the same way, and CompositePRM's joint roadmap is lazy in turn
// (the joint edges of its shortest path checked, and the path found again
// without those that fail).
TEST(LazyEdges, BaselinesOnLazyRoadmapsValidate) {
  Scenario sc = io::load_scenario(example("demo.yaml"));
  sc.planner.lazy_edges = true;
  for (Algorithm alg : {Algorithm::kDecoupledPrm, Algorithm::kCompositePrm}) {
    sc.planner.algorithm = alg;
    expect_valid(sc, plan_team(sc));
  }
}

// planner.threads: a split's two children planned side by side. The plan is
// the one-thread plan, in the exact mode and in the focal mode Scenario II
// is benchmarked with, on checked and on lazy roadmaps (a second child thrown
// away puts back the edges it removed). Side-by-side children must have
// happened, or the comparison proves nothing.
void expect_threads_plan_alike(Scenario sc) {
  CbsMpStats one_stats, two_stats;
  const Plan one = plan_cbs_mp(sc, nullptr, &one_stats);
  ASSERT_EQ(one.status, Status::kSolved);
  sc.planner.threads = 2;
  const Plan two = plan_cbs_mp(sc, nullptr, &two_stats);
  expect_valid(sc, two);
  test::expect_same_paths(one, two);
  EXPECT_EQ(one_stats.ct_expanded, two_stats.ct_expanded);
  EXPECT_EQ(one_stats.ct_generated, two_stats.ct_generated);
  EXPECT_EQ(one_stats.side_by_side, 0);
  EXPECT_GT(two_stats.side_by_side, 0) << "no split planned two children at once";
  // A child planned beside a sibling that was then kept alone is one more call.
  EXPECT_GE(two_stats.low_level_calls, one_stats.low_level_calls);

  sc.planner.lazy_edges = true;
  CbsMpStats lazy_stats;
  const Plan lazy_two = plan_cbs_mp(sc, nullptr, &lazy_stats);
  expect_valid(sc, lazy_two);
  EXPECT_GT(lazy_stats.side_by_side, 0);
  sc.planner.threads = 1;
  const Plan lazy_one = plan_cbs_mp(sc);
  test::expect_same_paths(lazy_one, lazy_two);
}

TEST(CbsMpThreads, ExactModeTwoArmsPlanAlike) {
  expect_threads_plan_alike(io::load_scenario(example("two-arms.yaml")));
}

TEST(CbsMpThreads, FourArmsExamplePlansAlike) {
  expect_threads_plan_alike(io::load_scenario(example("four-arms.yaml")));
}

TEST(CbsMpThreads, FocalModeScenarioIIPlansAlike) {
  Scenario sc = test::paper_fixture("arms-4");
  sc.planner.mode = PlannerMode::kFocal;
  sc.planner.suboptimality = 20;
  sc.planner.low_level_suboptimality = 10;
  sc.planner.split_interval = 1000;
  expect_threads_plan_alike(sc);
}

// Every roadmap of the set, vertex by vertex: each vertex's configuration
// and its edges (target, steps) in adjacency order.
std::vector<std::pair<Config, std::vector<std::pair<int, int>>>> edges_of(const RoadmapSet& set) {
  std::vector<std::pair<Config, std::vector<std::pair<int, int>>>> out;
  for (const auto& [key, prm] : set.roadmaps()) {
    for (int v = 0; v < prm->roadmap().num_vertices(); ++v) {
      out.emplace_back(prm->roadmap().vertex(v), std::vector<std::pair<int, int>>{});
      for (const RoadmapEdge& e : prm->roadmap().edges(v))
        out.back().second.emplace_back(e.to, e.steps);
    }
  }
  return out;
}

// Roadmaps built and grown up to planner.threads at a time are the
// one-thread roadmaps, vertex for vertex and edge for edge.
TEST(TeamThreads, RoadmapsBuiltAndGrownSideBySideAreTheOneThreadOnes) {
  Scenario sc = io::load_scenario(example("four-arms.yaml"));
  std::vector<size_t> all(sc.agents.size());
  std::iota(all.begin(), all.end(), size_t{0});
  auto build = [&](int threads, RoadmapSet* set) {
    sc.planner.threads = threads;
    Team team(sc, set);
    const Termination stop(60.0, nullptr);
    ASSERT_FALSE(team.prepare(stop).has_value());
    team.grow_agents(all, stop);
  };
  RoadmapSet one(sc.workspace), two(sc.workspace);
  build(1, &one);
  build(2, &two);
  ASSERT_EQ(one.roadmaps().size(), sc.agents.size());  // four roadmaps: something ran side by side
  EXPECT_EQ(edges_of(one), edges_of(two));
  EXPECT_GT(one.total_vertices(),
            static_cast<long>(sc.agents.size()) * sc.planner.roadmap_samples / 2);
}

// The demo's warehouse on lazy roadmaps, in focal mode: a child planned
// beside its sibling and thrown away may have removed edges that fail; they
// are put back, so the roadmaps end as the one-thread search leaves them
// (edge for edge, in order), and the plan is the one-thread plan. Whether a
// thrown-away child got as far as removing an edge depends on when it was
// stopped, so the comparison holds on every run and covers the put-back when
// one happened; Roadmap.RestoredEdgesAreBackWhereTheyWere and
// CbsConcurrent.ASiblingOfABypassIsAbandonedAndDiscarded cover the two
// halves deterministically.
TEST(CbsMpThreads, EdgesADiscardedChildRemovedArePutBack) {
  Scenario sc = io::load_scenario(example("demo.yaml"));
  sc.planner.lazy_edges = true;
  sc.planner.mode = PlannerMode::kFocal;
  sc.planner.suboptimality = 1.5;
  sc.planner.low_level_suboptimality = 1.5;
  for (uint64_t seed : {1, 2, 3, 4, 5, 6}) {
    sc.planner.seed = seed;
    RoadmapSet one_set(sc.workspace), two_set(sc.workspace);
    PlanContext context;
    context.reuse_plans = false;
    sc.planner.threads = 1;
    context.roadmaps = &one_set;
    const Plan one = plan_cbs_mp(sc, context);
    sc.planner.threads = 2;
    context.roadmaps = &two_set;
    CbsMpStats stats;
    const Plan two = plan_cbs_mp(sc, context, &stats);
    expect_valid(sc, two);
    test::expect_same_paths(one, two);
    EXPECT_EQ(edges_of(one_set), edges_of(two_set)) << "seed " << seed;
    EXPECT_LE(stats.side_by_side_discarded, stats.side_by_side);
  }
}

// The same, with every thrown-away child run to its end (the query's test
// switch), so that the put-back is exercised on every run rather than when
// timing lets a child reach its edge checks before it is stopped: edges are
// put back, and the roadmaps still end edge for edge as the one-thread run
// leaves them.
TEST(CbsMpThreads, EdgesAChildRunToItsEndRemovedArePutBack) {
  Scenario sc = io::load_scenario(example("demo.yaml"));
  sc.planner.lazy_edges = true;
  sc.planner.mode = PlannerMode::kFocal;
  sc.planner.suboptimality = 1.5;
  sc.planner.low_level_suboptimality = 1.5;
  long restored = 0, discarded = 0;
  for (uint64_t seed : {1, 2, 3, 4, 5, 6}) {
    sc.planner.seed = seed;
    Termination stop(60, nullptr);
    RoadmapSet one_set(sc.workspace), two_set(sc.workspace);
    sc.planner.threads = 1;
    Team one_team(sc, &one_set);
    ASSERT_FALSE(one_team.prepare(stop).has_value());
    const Plan one = query_cbs_mp(one_team, stop, true, nullptr);
    sc.planner.threads = 2;
    Team two_team(sc, &two_set);
    ASSERT_FALSE(two_team.prepare(stop).has_value());
    CbsMpQueryOptions finish_all;
    finish_all.finish_discarded_children = true;
    CbsMpStats stats;
    const Plan two = query_cbs_mp(two_team, stop, true, &stats, finish_all);
    expect_valid(sc, two);
    test::expect_same_paths(one, two);
    EXPECT_EQ(edges_of(one_set), edges_of(two_set)) << "seed " << seed;
    restored += stats.edges_restored;
    discarded += stats.side_by_side_discarded;
  }
  EXPECT_GT(discarded, 0);
  EXPECT_GT(restored, 0);
}

// Agents sharing one roadmap (crossing-8's boxes) are never planned at once:
// their low levels would check and cache the same roadmap.
TEST(CbsMpThreads, AgentsSharingARoadmapPlanOneAtATime) {
  Scenario sc = io::load_scenario(example("crossing-8.yaml"));
  const Plan one = plan_cbs_mp(sc);
  sc.planner.threads = 2;
  CbsMpStats stats;
  const Plan two = plan_cbs_mp(sc, nullptr, &stats);
  expect_valid(sc, two);
  test::expect_same_paths(one, two);
  EXPECT_EQ(stats.side_by_side, 0);
}

TEST(CbsMp, SameSeedSamePlan) {
  const Scenario sc = io::load_scenario(example("crossing-8.yaml"));
  const Plan a = plan_cbs_mp(sc);
  const Plan b = plan_cbs_mp(sc);
  ASSERT_EQ(a.status, Status::kSolved);
  test::expect_same_paths(a, b);
  EXPECT_EQ(a.stats.conflict_tree_nodes, b.stats.conflict_tree_nodes);
}

TEST(CbsMp, ThreeAlgorithmsWriteTheSamePlanFormat) {
  Scenario sc = io::load_scenario(example("heterogeneous.yaml"));
  for (Algorithm alg : {Algorithm::kCbsMp, Algorithm::kCompositePrm, Algorithm::kDecoupledPrm}) {
    sc.planner.algorithm = alg;
    const Plan plan = plan_team(sc);
    expect_valid(sc, plan);
    EXPECT_EQ(plan.algorithm, alg);
    EXPECT_EQ(plan.agents.size(), sc.agents.size());
  }
}

TEST(CbsMp, MakespanObjective) {
  Scenario sc = io::load_scenario(example("crossing-8.yaml"));
  sc.planner.objective = Objective::kMakespan;
  const Plan plan = plan_cbs_mp(sc);
  expect_valid(sc, plan);
  double makespan = 0;
  for (const AgentPath& p : plan.agents) makespan = std::max(makespan, p.arrival_time());
  EXPECT_NEAR(plan.cost, makespan, 1e-9);
}

// A 0.5 m box robot model, as scenario YAML.
constexpr const char* kBoxModel = R"(
robot_models:
  box:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0]
)";

Scenario room(const std::string& extra_obstacles, const std::string& goal_b) {
  const std::string text = R"(
workspace:
  name: rooms
  bounds: {min: [0, 0, 0], max: [10, 10, 1]}
  obstacles:
)" + extra_obstacles + kBoxModel +
                           R"(agents:
  - {id: free-one, model: box, start: [1, 1], goal: [9, 1]}
  - {id: boxed-out, model: box, start: [1, 9], goal: )" +
                           goal_b + R"(}
planner: {time_limit: 30}
)";
  return io::parse_scenario(text, "rooms.yaml", ".");
}

TEST(CbsMp, GoalInsideObstacleIsInfeasibleNamingTheAgent) {
  const Scenario sc =
      room("    - {shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}", "[5, 5]");
  const Plan plan = plan_cbs_mp(sc);
  EXPECT_EQ(plan.status, Status::kInfeasible);
  ASSERT_TRUE(plan.error.has_value());
  EXPECT_EQ(plan.error->code, "goal_in_collision");
  EXPECT_EQ(plan.error->agent, "boxed-out");
  EXPECT_EQ(plan.stats.roadmap_growths, 0);
}

TEST(CbsMp, GoalInClosedRoomIsInfeasibleNamingTheAgent) {
  // Four walls around (7, 7): nothing gets in or out.
  const Scenario sc =
      io::load_scenario(std::string(MRMP_SOURCE_DIR) + "/tests/data/walled-room.yaml");
  const Plan plan = plan_cbs_mp(sc);
  EXPECT_EQ(plan.status, Status::kInfeasible);
  ASSERT_TRUE(plan.error.has_value());
  EXPECT_EQ(plan.error->code, "infeasible");
  EXPECT_EQ(plan.error->agent, "boxed-out");
  // The same with lazy roadmaps, whose unchecked edges cross the walls until
  // the walks through them are checked.
  Scenario lazy = sc;
  lazy.planner.lazy_edges = true;
  const Plan lazy_plan = plan_cbs_mp(lazy);
  EXPECT_EQ(lazy_plan.status, Status::kInfeasible);
  ASSERT_TRUE(lazy_plan.error.has_value());
  EXPECT_EQ(lazy_plan.error->code, "infeasible");
  EXPECT_EQ(lazy_plan.error->agent, "boxed-out");
}

TEST(CbsMp, RequestOverLimitsIsInvalid) {
  Scenario sc = room("    []", "[9, 9]");
  sc.planner.time_limit = 1e9;
  EXPECT_EQ(plan_cbs_mp(sc).status, Status::kInvalidRequest);
  sc.planner.time_limit = 10;
  sc.planner.conflict_tree_limit = 0;
  EXPECT_EQ(plan_cbs_mp(sc).status, Status::kInvalidRequest);
  sc.planner.conflict_tree_limit = 64;
  sc.planner.improve_rounds = -1;
  const Plan negative = plan_cbs_mp(sc);
  EXPECT_EQ(negative.status, Status::kInvalidRequest);
  ASSERT_TRUE(negative.error.has_value());
  EXPECT_EQ(negative.error->code, "invalid_option");
}

TEST(CbsMp, CancelFlagStopsThePlanner) {
  const Scenario sc = io::load_scenario(example("crossing-8.yaml"));
  std::atomic<bool> cancel{true};
  EXPECT_EQ(plan_cbs_mp(sc, &cancel).status, Status::kCancelled);
  EXPECT_EQ(plan_composite_prm(sc, &cancel).status, Status::kCancelled);
}

TEST(CbsMp, DeadlineGivesTimeout) {
  // A deadline that has passed by the planner's first check: a timeout, and
  // at once, whatever the machine's speed.
  Scenario sc = test::paper_fixture("arms-8");
  sc.planner.mode = PlannerMode::kFocal;
  sc.planner.suboptimality = 1.5;
  sc.planner.time_limit = 1e-6;
  const Plan plan = plan_cbs_mp(sc);
  EXPECT_EQ(plan.status, Status::kTimeout);
  // Generous: the bound is that the deadline is kept to within a low-level
  // call or a roadmap round, not how fast this machine is.
  EXPECT_LT(plan.stats.planning_time_s, 5.0);
}

// A budget in units of work ends the request as its deadline would, after
// the same work on every machine: the same status and the same counts twice.
TEST(CbsMp, WorkBudgetGivesTimeoutAfterTheSameWork) {
  Scenario sc = test::paper_fixture("arms-8");
  sc.planner.mode = PlannerMode::kFocal;
  sc.planner.suboptimality = 1.5;
  sc.planner.time_limit = 3600;
  PlanContext context;
  context.work_budget = 2000;
  CbsMpStats a, b;
  const Plan pa = plan_cbs_mp(sc, context, &a);
  const Plan pb = plan_cbs_mp(sc, context, &b);
  EXPECT_EQ(pa.status, Status::kTimeout);
  EXPECT_EQ(pb.status, Status::kTimeout);
  EXPECT_EQ(a.ct_expanded, b.ct_expanded);
  EXPECT_EQ(a.low_level_expansions, b.low_level_expansions);
  EXPECT_EQ(a.roadmap_growths, b.roadmap_growths);
}

// Scenario II's interlocked arms on denser roadmaps: the interval split of
// an early conflict left both arms no first move (a neighbour sweeps in for
// eleven steps), every tree died at its root's first split, and the
// roadmaps grew again and again, ten times in 2 s, around the same dead
// split. Weaker splits (a shorter interval, then the conflict's sub-step)
// keep the tree going instead.
TEST(CbsMp, ADeadIntervalSplitIsWeakenedNotGrownAround) {
  Scenario sc = test::paper_fixture("arms-8");
  sc.planner.roadmap_samples = 1000;
  sc.planner.seed = 1;
  sc.planner.mode = PlannerMode::kFocal;
  sc.planner.suboptimality = 1.5;
  sc.planner.low_level_suboptimality = 1.5;
  sc.planner.time_limit = 3600;
  // A fixed amount of work instead of a wall-clock deadline, so that the
  // counts below are the same on a fast machine and a slow one.
  PlanContext context;
  context.work_budget = 20000;  // about what 4 s of search did on this machine
  CbsMpStats stats;
  const Plan plan = plan_cbs_mp(sc, context, &stats);
  EXPECT_EQ(plan.status, Status::kTimeout);
  EXPECT_GE(stats.weakened_splits, 1);
  // Before: one node per query (ct_expanded == queries), a growth after each.
  EXPECT_GT(stats.ct_expanded, 2 * stats.queries);
  EXPECT_LE(stats.roadmap_growths, 3);
}

// A target conflict: "parker" reaches its goal, in the middle of a corridor
// 0.9 m wide, in about 1.7 s from an alcove above it, while "through" must
// run the whole corridor past that point. Resting there, parker blocks
// the corridor for ever, so the interval split only moves the collision on;
// the target split makes parker arrive after the collision, or through avoid
// parker's goal from the collision on, which it cannot. The plan validates,
// and parker comes to rest only after through has left that stretch of the
// corridor. No waiting, as in the paper: parker must loiter in the alcove.
TEST(CbsMp, ARobotRestingAtItsGoalIsSplitAsATargetConflict) {
  const Scenario sc = io::parse_scenario(R"(
workspace:
  name: corridor-with-alcove
  bounds: {min: [0, 0, 0], max: [10, 4, 1]}
  obstacles:
    - {shape: box, size: [10, 1.05, 1], pose: {xyz: [5, 0.525, 0.5]}}
    - {shape: box, size: [4.45, 2.05, 1], pose: {xyz: [2.225, 2.975, 0.5]}}
    - {shape: box, size: [4.45, 2.05, 1], pose: {xyz: [7.775, 2.975, 0.5]}}
)" + std::string(kBoxModel) + R"(agents:
  - {id: through, model: box, start: [0.5, 1.5], goal: [9.5, 1.5]}
  - {id: parker, model: box, start: [5, 3.2], goal: [5, 1.5]}
planner: {time_limit: 30, seed: 4, allow_wait: false, mode: focal, focal: {suboptimality: 1.5,
          low_level_suboptimality: 1.5}}
)",
                                         "corridor.yaml", ".");
  CbsMpStats stats;
  const Plan plan = plan_cbs_mp(sc, nullptr, &stats);
  expect_valid(sc, plan);
  EXPECT_GE(stats.target_splits, 1);
  ASSERT_EQ(plan.agents.size(), 2u);
  const AgentPath& through = plan.agents[0];
  const AgentPath& parker = plan.agents[1];
  // The last time through is within reach of parker's goal (boxes 0.5 m wide).
  double passed = 0;
  for (const auto& w : through.waypoints) {
    if (w.q[0] < 5.5) passed = std::max(passed, w.t);
  }
  EXPECT_GT(parker.arrival_time(), passed);
  const Plan again = plan_cbs_mp(sc);
  test::expect_same_paths(plan, again);
}

// Focal mode's improvement phase, on Scenario IV's smallest roadmaps (16
// crossing robots, 10 samples each, held fixed): replanning one agent at a
// time against the others lowers the focal search's cost, the plan still
// validates, the same seed gives the same plan, and on the very same roadmaps
// it costs no more than the prioritized planner's (which cost more before).
TEST(CbsMp, ImprovementPhaseLowersTheFocalPlansCost) {
  Scenario sc = test::paper_fixture("crossing-16");
  sc.planner.seed = 3;
  sc.planner.roadmap_samples = 10;
  sc.planner.conflict_tree_limit = 1 << 20;
  sc.planner.mode = PlannerMode::kFocal;
  sc.planner.suboptimality = 1.1;
  sc.planner.low_level_suboptimality = 1.1;
  Team team(sc);
  Termination stop(60, nullptr);
  ASSERT_FALSE(team.prepare(stop, 0).has_value());
  sc.planner.improve_rounds = 0;
  CbsMpStats before_stats;
  const Plan before = query_cbs_mp(team, stop, false, &before_stats);
  expect_valid(sc, before);
  EXPECT_EQ(before_stats.improve_calls, 0);
  EXPECT_EQ(before_stats.improve_s, 0.0);
  sc.planner.improve_rounds = 4;
  CbsMpStats stats;
  const Plan improved = query_cbs_mp(team, stop, false, &stats);
  expect_valid(sc, improved);
  EXPECT_GE(stats.improved_paths, 1);
  EXPECT_GT(stats.improve_s, 0.0);
  EXPECT_LT(improved.cost, before.cost - 1e-9);
  EXPECT_DOUBLE_EQ(improved.lower_bound, before.lower_bound);
  // The same conflict tree under both: the phase only runs after it.
  EXPECT_EQ(stats.ct_expanded, before_stats.ct_expanded);
  const Plan decoupled = query_decoupled_prm(team, stop, false);
  ASSERT_EQ(decoupled.status, Status::kSolved);
  EXPECT_GT(before.cost, decoupled.cost);
  EXPECT_LE(improved.cost, decoupled.cost);
  test::expect_same_paths(improved, query_cbs_mp(team, stop, false, nullptr));
  // The whole request reports the phase's time in its statistics, and the
  // plan file carries it.
  const Plan planned = plan_cbs_mp(sc);
  expect_valid(sc, planned);
  EXPECT_GT(planned.stats.improve_s, 0.0);
  EXPECT_DOUBLE_EQ(io::plan_from_json(io::plan_to_json(planned)).stats.improve_s,
                   planned.stats.improve_s);
}

// Roadmaps grown by one request: the same request again starts at their
// level, needs no growth and returns the same plan (it used to overflow the
// first limit and grow them on every repeat).
TEST(CbsMp, RepeatOnGrownRoadmapsNeedsNoGrowth) {
  Scenario sc = io::load_scenario(example("crossing-16.yaml"));
  sc.planner.seed = 4;  // this seed's cold run grows its roadmaps once
  RoadmapSet set(sc.workspace);
  PlanContext ctx;
  ctx.roadmaps = &set;
  const Plan cold = plan_cbs_mp(sc, ctx);
  ASSERT_EQ(cold.status, Status::kSolved);
  ASSERT_GE(cold.stats.roadmap_growths, 1);
  const long vertices = set.total_vertices();
  ctx.reuse_plans = false;  // search again, not the plan memo
  const Plan warm = plan_cbs_mp(sc, ctx);
  ASSERT_EQ(warm.status, Status::kSolved);
  EXPECT_EQ(warm.stats.roadmap_growths, 0);
  EXPECT_EQ(set.total_vertices(), vertices);
  EXPECT_LE(warm.cost, cold.cost + 1e-9);
  test::expect_same_paths(cold, warm);
  expect_valid(sc, warm);
}

// Plans `sc` with a focal bound of w on both levels, on `ctx`'s roadmaps: the
// plan validates, its bound is positive and at most its cost, and the same
// seed plans it again.
Plan expect_focal_plan_repeats(Scenario& sc, double w, const PlanContext& ctx) {
  sc.planner.mode = w > 1.0 ? PlannerMode::kFocal : PlannerMode::kExact;
  sc.planner.suboptimality = w;
  sc.planner.low_level_suboptimality = w;
  const Plan plan = plan_cbs_mp(sc, ctx);
  EXPECT_EQ(plan.status, Status::kSolved);
  expect_valid(sc, plan);
  EXPECT_GT(plan.lower_bound, 0.0);
  EXPECT_LE(plan.lower_bound, plan.cost + 1e-9);
  const Plan again = plan_cbs_mp(sc, ctx);
  test::expect_same_paths(plan, again);
  EXPECT_NEAR(again.cost, plan.cost, 1e-9);
  return plan;
}

// ECBS mode (a focal bound on both levels): the plan validates, its bound is
// a real one below its cost (the agents' shortest arrivals alone, as no
// certificate runs: at most the exact search's certified bound on the same
// roadmaps), and the same seed gives the same plan.
TEST(CbsMp, FocalLowLevelPlansValidateWithTheirBound) {
  Scenario sc = io::load_scenario(example("crossing-8.yaml"));
  RoadmapSet set(sc.workspace);
  PlanContext ctx;
  ctx.roadmaps = &set;
  ctx.reuse_plans = false;
  const Plan plan = expect_focal_plan_repeats(sc, 1.1, ctx);
  // The exact search on the same (kept) roadmaps.
  Scenario exact = sc;
  exact.planner.mode = PlannerMode::kExact;
  exact.planner.suboptimality = 1.0;
  exact.planner.low_level_suboptimality = 1.0;
  const Plan best = plan_cbs_mp(exact, ctx);
  expect_valid(exact, best);
  if (best.stats.roadmap_growths == 0) {
    EXPECT_LE(plan.lower_bound, best.lower_bound + 1e-9);
    EXPECT_LE(best.lower_bound, plan.cost + 1e-9);
  }
}

// ECBS on arms, whose boxes are loose: the focal low level counts conflicts
// with the FCL narrow phase (exact_counts_ in cbs_mp.cpp), and the motion
// check filters constraints by bounding spheres. The plan validates under the
// finer independent check, and the same seed repeats it.
TEST(CbsMp, FocalLowLevelOnArmsValidates) {
  Scenario sc = io::load_scenario(example("two-arms.yaml"));
  RoadmapSet set(sc.workspace);
  PlanContext ctx;
  ctx.roadmaps = &set;
  ctx.reuse_plans = false;
  expect_focal_plan_repeats(sc, 1.5, ctx);
}

// A conflict tree past its memory budget ends the request with memory_limit
// (a timeout), not with the machine's memory exhausted; with room it solves.
TEST(CbsMp, MemoryLimitEndsTheSearch) {
  Scenario sc = io::load_scenario(example("crossing-8.yaml"));
  sc.planner.mode = PlannerMode::kExact;
  sc.planner.suboptimality = 1.0;
  PlanContext tight;
  tight.limits.max_tree_memory_mb = 0.05;  // a few nodes' paths
  CbsMpStats stats;
  const Plan plan = plan_cbs_mp(sc, tight, &stats);
  EXPECT_EQ(plan.status, Status::kTimeout);
  ASSERT_TRUE(plan.error.has_value());
  EXPECT_EQ(plan.error->code, "memory_limit");
  // It stopped early, after replanning some agent (a bypass does not count as
  // an expansion, so the expanded count may be 0).
  EXPECT_GT(stats.low_level_calls, static_cast<long>(sc.agents.size()));
  EXPECT_LT(stats.ct_expanded, 20);
  const Plan roomy = plan_cbs_mp(sc, PlanContext{});
  EXPECT_EQ(roomy.status, Status::kSolved);
  expect_valid(sc, roomy);
}

TEST(CompositePrm, SmallTeamSolvesAndValidates) {
  Scenario sc = io::load_scenario(example("two-arms.yaml"));
  sc.planner.algorithm = Algorithm::kCompositePrm;
  const Plan plan = plan_composite_prm(sc);
  expect_valid(sc, plan);
  EXPECT_GT(plan.stats.roadmap_vertices.at("joint"), 2);
}

// Random 2-3 robot teams in an open room: CBS-MP plans validate, its bound is
// below its cost, and on the very same roadmaps it never costs more than the
// prioritized planner (whose plan lies in the set CBS-MP is optimal over).
TEST(CbsMpProperty, ValidAndNoWorseThanDecoupledOnTheSameRoadmaps) {
  const Scenario base = io::load_scenario(example("crossing-8.yaml"));
  const bool ok = rc::check("random small teams", [&] {
    Scenario sc = base;
    const int n = *rc::gen::inRange(2, 4);
    sc.agents.resize(static_cast<size_t>(n));
    sc.planner.seed = *rc::gen::inRange<uint64_t>(1, 100000);
    sc.planner.roadmap_samples = *rc::gen::inRange(30, 120);
    sc.planner.allow_wait = *rc::gen::arbitrary<bool>();
    sc.planner.objective =
        *rc::gen::arbitrary<bool>() ? Objective::kSumOfCosts : Objective::kMakespan;
    sc.planner.conflict_tree_limit = 5000;
    sc.planner.certify_limit = 5000;
    for (int i = 0; i < n; ++i) {
      Agent& a = sc.agents[static_cast<size_t>(i)];
      a.start = Config(2);
      a.goal = Config(2);
      a.start << 0.5 + 3.0 * i, 0.5 + 0.1 * *rc::gen::inRange(0, 30);
      a.goal << 0.5 + 0.1 * *rc::gen::inRange(0, 90), 9.5 - 1.0 * i;
    }
    if (Team::check_request(sc)) RC_DISCARD("overlapping starts or goals");
    // A case that runs out of time is discarded (RC_PRE below), so the
    // deadline only bounds what such a case costs: at 20 s, three timeouts
    // and three cases over 8 s made up 95 of one run's 106 s (RC_PARAMS=seed=2).
    Termination stop(8, nullptr);
    Team team(sc);
    if (team.prepare(stop, 0)) RC_DISCARD("start and goal not joined");
    const Plan cbs = query_cbs_mp(team, stop, false, nullptr);
    RC_PRE(cbs.status == Status::kSolved);
    const ValidationReport report = validate_plan(sc, cbs);
    RC_ASSERT(!report.violation.has_value());
    RC_ASSERT(cbs.lower_bound <= cbs.cost + 1e-9);
    const Plan decoupled = query_decoupled_prm(team, stop, false);
    if (decoupled.status == Status::kSolved) {
      double cost = 0;
      for (const AgentPath& p : decoupled.agents) {
        cost = sc.planner.objective == Objective::kSumOfCosts ? cost + p.arrival_time()
                                                              : std::max(cost, p.arrival_time());
      }
      RC_ASSERT(cbs.cost <= cost + 1e-9);
    }
  });
  EXPECT_TRUE(ok);
}

}  // namespace
}  // namespace mrmp
