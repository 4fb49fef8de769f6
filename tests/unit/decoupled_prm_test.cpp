// The prioritized (DecoupledPRM) planner and the space-time search under it.
// Every plan produced here goes through the independent validator.
#include "mrmp/core/decoupled_prm.h"

#include <gtest/gtest.h>
#include <rapidcheck.h>

#include <atomic>

#include "mrmp/core/plan_validator.h"
#include "mrmp/core/space_time_search.h"
#include "mrmp/core/team.h"
#include "mrmp/io/scenario_loader.h"
#include "paper_fixtures.h"
#include "test_util.h"

namespace mrmp {
namespace {

using test::example;
using test::expect_valid;

class ExamplePlans : public ::testing::TestWithParam<std::string> {};

TEST_P(ExamplePlans, SolvesAndValidates) {
  const Scenario sc = io::load_scenario(example(GetParam()));
  const Plan plan = plan_decoupled_prm(sc);
  expect_valid(sc, plan);
  ASSERT_EQ(plan.agents.size(), sc.agents.size());
  EXPECT_GE(plan.cost + 1e-9, plan.lower_bound);
  double sum = 0;
  for (const AgentPath& p : plan.agents) sum += p.arrival_time();
  EXPECT_NEAR(plan.cost, sum, 1e-9);
  for (const Agent& a : sc.agents) EXPECT_GT(plan.stats.roadmap_vertices.at(a.id), 0);
}

INSTANTIATE_TEST_SUITE_P(Examples, ExamplePlans,
                         ::testing::Values("demo.yaml", "crossing-8.yaml", "two-arms.yaml",
                                           "heterogeneous.yaml"),
                         [](const auto& param_info) {
                           return test::example_test_name(param_info.param);
                         });

TEST(DecoupledPrm, SameSeedSamePlan) {
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  const Plan a = plan_decoupled_prm(sc);
  const Plan b = plan_decoupled_prm(sc);
  ASSERT_EQ(a.status, Status::kSolved);
  test::expect_same_paths(a, b);
  EXPECT_EQ(a.cost, b.cost);
}

TEST(DecoupledPrm, MakespanObjective) {
  Scenario sc = io::load_scenario(example("crossing-8.yaml"));
  sc.planner.objective = Objective::kMakespan;
  const Plan plan = plan_decoupled_prm(sc);
  expect_valid(sc, plan);
  double makespan = 0;
  for (const AgentPath& p : plan.agents) makespan = std::max(makespan, p.arrival_time());
  EXPECT_DOUBLE_EQ(plan.cost, makespan);
}

// Two shuttles in a corridor split by a wall: the second one cannot reach its goal.
Scenario walled(double wall_gap) {
  const std::string text = R"(
workspace:
  name: walled
  bounds: {min: [0, 0, 0], max: [10, 4, 1]}
  obstacles:
    - {shape: box, size: [0.4, )" +
                           std::to_string(4.0 - wall_gap) + R"(, 1], pose: {xyz: [5, )" +
                           std::to_string((4.0 + wall_gap) / 2.0) + R"(, 0.5]}}
robot_models:
  shuttle:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0]
agents:
  - {id: stays-left, model: shuttle, start: [1, 1], goal: [2, 3]}
  - {id: crosses, model: shuttle, start: [1, 3], goal: [9, 2]}
planner: {time_limit: 30, roadmap: {samples: 100, growth_samples: 100}}
)";
  return io::parse_scenario(text, "walled.yaml", ".");
}

TEST(DecoupledPrm, DisconnectedGoalIsInfeasibleNamingTheAgent) {
  const Scenario sc = walled(0.0);
  const Plan plan = plan_decoupled_prm(sc);
  EXPECT_EQ(plan.status, Status::kInfeasible);
  ASSERT_TRUE(plan.error.has_value());
  EXPECT_EQ(plan.error->code, "infeasible");
  EXPECT_EQ(plan.error->agent, "crosses");
  EXPECT_NE(plan.error->message.find("components"), std::string::npos);
}

TEST(DecoupledPrm, GapInTheWallIsFound) {
  const Scenario sc = walled(1.2);
  expect_valid(sc, plan_decoupled_prm(sc));
}

TEST(DecoupledPrm, StartInsideObstacleIsInvalidRequest) {
  Scenario sc = walled(1.2);
  sc.agents[1].start = Config::Constant(2, 0.0);
  sc.agents[1].start << 5.0, 0.2;
  const Plan plan = plan_decoupled_prm(sc);
  EXPECT_EQ(plan.status, Status::kInvalidRequest);
  ASSERT_TRUE(plan.error.has_value());
  EXPECT_EQ(plan.error->code, "invalid_start");
  EXPECT_EQ(plan.error->agent, "crosses");
}

TEST(DecoupledPrm, NonFiniteGoalIsRejectedBeforeCollisionChecks) {
  Scenario sc = walled(1.2);
  sc.agents[0].goal[0] = std::nan("");
  const Plan plan = plan_decoupled_prm(sc);
  EXPECT_EQ(plan.status, Status::kInvalidRequest);
  EXPECT_EQ(plan.error->code, "non_finite");
  EXPECT_EQ(plan.error->agent, "stays-left");
}

TEST(DecoupledPrm, OverlappingGoalsAreInfeasible) {
  Scenario sc = walled(1.2);
  sc.agents[1].goal = sc.agents[0].goal;
  sc.agents[1].goal[0] += 0.3;
  const Plan plan = plan_decoupled_prm(sc);
  EXPECT_EQ(plan.status, Status::kInfeasible);
  EXPECT_EQ(plan.error->code, "goal_collision");
}

TEST(DecoupledPrm, RequestsOverLimitsAreRejected) {
  Scenario sc = walled(1.2);
  sc.planner.time_limit = 1e6;
  Plan plan = plan_decoupled_prm(sc);
  EXPECT_EQ(plan.status, Status::kInvalidRequest);
  EXPECT_EQ(plan.error->code, "time_limit_exceeded");
  sc.planner.time_limit = 0;
  EXPECT_EQ(Team::check_request(sc)->code, "invalid_time_limit");
  sc.planner.time_limit = 1e6;
  RequestLimits limits;
  limits.max_agents = 1;
  sc.planner.time_limit = 10;
  auto err = Team::check_request(sc, limits);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->code, "team_too_large");
  sc.planner.split_interval = 0;
  err = Team::check_request(sc);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->code, "invalid_option");
  EXPECT_NE(err->message.find("split_interval"), std::string::npos) << err->message;
  sc.planner.split_interval = kMaxSplitInterval + 1;  // the DDS request has no loader in front
  err = Team::check_request(sc);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->code, "invalid_option");
  sc.planner.split_interval = PlannerOptions{}.split_interval;
  for (int threads : {0, kMaxPlannerThreads + 1}) {
    sc.planner.threads = threads;
    err = Team::check_request(sc);
    ASSERT_TRUE(err.has_value());
    EXPECT_EQ(err->code, "invalid_option");
    EXPECT_NE(err->message.find("planner.threads"), std::string::npos) << err->message;
  }
}

TEST(DecoupledPrm, CancelledBeforeStart) {
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  std::atomic<bool> cancel{true};
  const Plan plan = plan_decoupled_prm(sc, &cancel);
  EXPECT_EQ(plan.status, Status::kCancelled);
}

// A line roadmap 0 - 1 - 2 - 3 with unit-step edges.
Roadmap line_roadmap(const RobotModel& model) {
  Roadmap rm(model);
  for (int i = 0; i < 4; ++i) rm.add_vertex(Config::Constant(2, static_cast<double>(i)));
  for (int i = 0; i < 3; ++i) rm.add_edge(i, i + 1, 1, 1.0);
  return rm;
}

RobotModel point_model() {
  Shape s;
  s.kind = ShapeKind::kSphere;
  s.radius = 0.1;
  return RobotModel("point", RobotKind::kHolonomic2d, {s}, {}, Eigen::Vector2d(1, 1));
}

// The improvement phase's screen (may_avoid) checks the moving robots at
// whole steps only: it may let a walk through that plan_avoiding refuses, never
// the reverse. Arms planned in turn, each against the earlier ones, over a
// range of horizons from too short to long enough.
TEST(PlanAvoiding, WholeStepScreenNeverRulesOutAWalk) {
  int found = 0, screened_out = 0, let_through = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    Scenario sc = test::paper_fixture("arms-4");
    sc.planner.seed = seed;
    Team team(sc);
    const Termination stop(60, nullptr, nullptr);
    ASSERT_FALSE(team.prepare(stop).has_value());
    TimedObstacles moving(10);
    for (const TeamAgent& ta : team.agents()) {
      const int hold = moving.rest_step(*ta.robot, ta.prm->roadmap().vertex(ta.goal));
      const int alone = ta.prm->steps_to(ta.goal)->steps[static_cast<size_t>(ta.start)];
      SpaceTimeResult last;
      for (int max_step = alone; max_step <= alone + 30; ++max_step) {
        const SpaceTimeResult full = plan_avoiding(ta, moving, false, hold, max_step, nullptr);
        const bool screen = may_avoid(ta, moving, false, hold, max_step, nullptr);
        if (full.found) {
          ++found;
          EXPECT_TRUE(screen) << "seed " << seed << " " << ta.agent->id << " by " << max_step;
          last = full;
        } else {
          ++(screen ? let_through : screened_out);
        }
      }
      ASSERT_TRUE(last.found) << "seed " << seed << " " << ta.agent->id;
      moving.add(ta.robot, sample_path(*ta.prm, last.path, 10));
    }
  }
  EXPECT_GT(found, 0);
  EXPECT_GT(screened_out, 0);  // the screen does rule out horizons
  RecordProperty("screened_out", screened_out);
  RecordProperty("let_through", let_through);
}

TEST(SpaceTimeSearch, LaterArrivalAvoidsAConstraint) {
  const RobotModel model = point_model();
  const Roadmap rm = line_roadmap(model);
  const std::vector<int> h = steps_to_goal(rm, 3);
  EXPECT_EQ(h, (std::vector<int>{3, 2, 1, 0}));
  SpaceTimeQuery q;
  q.roadmap = &rm;
  q.start = 0;
  q.goal = 3;
  q.heuristic = &h;
  q.max_step = 20;
  // Vertex 2 is taken at step 2: without waiting the walk must go back and forth.
  q.motion_ok = [](int, int v, int t0, int steps) { return !(v == 2 && t0 + steps == 2); };
  SpaceTimeResult r = space_time_astar(q);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.path.back().step, 5);  // 0-1-0-1-2-3 or similar: two steps lost
  q.allow_wait = true;
  r = space_time_astar(q);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.path.back().step, 4);  // one wait
}

TEST(SpaceTimeSearch, GoalHoldingDelaysArrival) {
  const RobotModel model = point_model();
  const Roadmap rm = line_roadmap(model);
  const std::vector<int> h = steps_to_goal(rm, 3);
  SpaceTimeQuery q;
  q.roadmap = &rm;
  q.start = 0;
  q.goal = 3;
  q.heuristic = &h;
  q.max_step = 20;
  q.allow_wait = true;
  q.goal_hold_from = 6;
  q.motion_ok = [](int, int, int, int) { return true; };
  const SpaceTimeResult r = space_time_astar(q);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.path.back().step, 6);
  EXPECT_EQ(r.path.back().vertex, 3);
}

TEST(SpaceTimeSearch, HorizonBoundsTheSearch) {
  const RobotModel model = point_model();
  const Roadmap rm = line_roadmap(model);
  const std::vector<int> h = steps_to_goal(rm, 3);
  SpaceTimeQuery q;
  q.roadmap = &rm;
  q.start = 0;
  q.goal = 3;
  q.heuristic = &h;
  q.max_step = 2;
  q.motion_ok = [](int, int, int, int) { return true; };
  EXPECT_FALSE(space_time_astar(q).found);
}

// Random small teams of box robots in an open room: whatever is solved must validate.
TEST(DecoupledPrmProperty, SolvedPlansValidate) {
  const Scenario base = io::load_scenario(example("crossing-8.yaml"));
  const bool ok = rc::check("random 2-3 robot teams", [&] {
    Scenario sc = base;
    const int n = *rc::gen::inRange(2, 4);
    sc.agents.resize(static_cast<size_t>(n));
    sc.planner.seed = *rc::gen::inRange<uint64_t>(1, 1000);
    sc.planner.roadmap_samples = 80;
    sc.planner.time_limit = 10;
    for (int i = 0; i < n; ++i) {
      Agent& a = sc.agents[static_cast<size_t>(i)];
      a.start = Config(2);
      a.goal = Config(2);
      // Distinct lanes keep starts and goals apart; the crossing is random.
      a.start << 0.5 + 3.0 * i, 0.5 + 0.1 * *rc::gen::inRange(0, 10);
      a.goal << 0.5 + 0.1 * *rc::gen::inRange(0, 90), 9.5 - 1.0 * i;
    }
    if (Team::check_request(sc)) RC_DISCARD("overlapping starts or goals");
    const Plan plan = plan_decoupled_prm(sc);
    RC_PRE(plan.status == Status::kSolved);
    const ValidationReport report = validate_plan(sc, plan);
    RC_ASSERT(!report.violation.has_value());
  });
  EXPECT_TRUE(ok);
}

// A pseudo-random function of (u, v, t0) for the given salt: the random
// constraints and conflict counts of the space-time search's property tests.
uint64_t scramble(uint64_t salt, int u, int v, int t0) {
  uint64_t x = salt ^ (static_cast<uint64_t>(u) * 73856093u) ^
               (static_cast<uint64_t>(v) * 19349663u) ^ (static_cast<uint64_t>(t0) * 83492791u);
  x ^= x >> 13;
  x *= 0x9E3779B97F4A7C15ull;
  return x >> 40;
}

// A random connected roadmap of 4 to max_vertices - 1 vertices (a random
// tree, then random extra edges; 1 to 3 steps each), inside a property.
Roadmap random_roadmap(const RobotModel& model, int max_vertices) {
  const int n = *rc::gen::inRange(4, max_vertices);
  Roadmap rm(model);
  for (int i = 0; i < n; ++i) rm.add_vertex(Config::Constant(2, static_cast<double>(i)));
  for (int i = 1; i < n; ++i) rm.add_edge(*rc::gen::inRange(0, i), i, *rc::gen::inRange(1, 4), 1.0);
  const int extra = *rc::gen::inRange(0, 2 * n);
  for (int e = 0; e < extra; ++e) {
    const int a = *rc::gen::inRange(0, n);
    const int b = *rc::gen::inRange(0, n);
    if (a != b) rm.add_edge(a, b, *rc::gen::inRange(1, 4), 1.0);
  }
  return rm;
}

// A query from vertex 0 to `goal`, with a random choice of waits and of the
// step from which the goal can be held (inside a property).
SpaceTimeQuery random_query(int goal, const std::vector<int>& h) {
  SpaceTimeQuery q;
  q.start = 0;
  q.goal = goal;
  q.heuristic = &h;
  q.max_step = 60;
  q.allow_wait = *rc::gen::arbitrary<bool>();
  q.goal_hold_from = *rc::gen::inRange(0, 8);
  return q;
}

// The focal low level (ECBS) on random roadmaps, against exact A* on the same
// query: it finds a walk whenever A* does, arriving no later than w times
// A*'s arrival; its lower bound is at most that arrival; and its walk is a
// real walk that obeys the same constraints, with the conflicts it reports.
TEST(SpaceTimeSearchProperty, FocalIsBoundedAndObeysItsConstraints) {
  const RobotModel model = point_model();
  const bool ok = rc::check("random roadmaps, constraints and conflicts", [&] {
    const Roadmap rm = random_roadmap(model, 30);
    const int n = rm.num_vertices();
    const int goal = *rc::gen::inRange(1, n);
    const std::vector<int> h = steps_to_goal(rm, goal);
    const uint64_t salt = *rc::gen::inRange<uint64_t>(1, 1u << 30);
    auto mix = [salt](int u, int v, int t0) { return scramble(salt, u, v, t0); };
    SpaceTimeQuery q = random_query(goal, h);
    q.roadmap = &rm;
    q.motion_ok = [&](int u, int v, int t0, int) { return mix(u, v, t0) % 5 != 0; };
    q.conflicts = [&](int u, int v, int t0, int) { return static_cast<int>(mix(v, u, t0) % 3); };
    const SpaceTimeResult exact = space_time_astar(q);
    q.suboptimality = *rc::gen::element(1.1, 1.5, 2.0);
    const SpaceTimeResult focal = space_time_astar(q);
    RC_ASSERT(focal.found == exact.found);
    if (!exact.found) return;
    const int best = exact.path.back().step;
    RC_ASSERT(exact.lower_bound == best);
    RC_ASSERT(focal.path.back().step <= static_cast<int>(q.suboptimality * best + 1e-9));
    RC_ASSERT(focal.lower_bound <= best);
    // A real walk from the start to the goal, obeying the constraints, with
    // the conflicts it reports.
    RC_ASSERT(focal.path.front().vertex == 0);
    RC_ASSERT(focal.path.front().step == 0);
    RC_ASSERT(focal.path.back().vertex == goal);
    RC_ASSERT(focal.path.back().step >= q.goal_hold_from);
    int conflicts = 0;
    for (size_t i = 1; i < focal.path.size(); ++i) {
      const TimedState& a = focal.path[i - 1];
      const TimedState& b = focal.path[i];
      const int steps = b.step - a.step;
      bool edge = a.vertex == b.vertex && steps == 1 && q.allow_wait;
      for (const RoadmapEdge& e : rm.edges(a.vertex))
        edge = edge || (e.to == b.vertex && e.steps == steps);
      RC_ASSERT(edge);
      RC_ASSERT(q.motion_ok(a.vertex, b.vertex, a.step, steps));
      conflicts += q.conflicts(a.vertex, b.vertex, a.step, steps);
    }
    RC_ASSERT(conflicts == focal.conflicts);
  });
  EXPECT_TRUE(ok);
}

// The focal search checks motions against the constraints lazily (when a
// state first reaches the top of FOCAL or holds the smallest open f). That
// must not change what it does: with constraints that do not depend on time,
// the same search on a roadmap from which the failing edges were removed
// (so no failing motion is ever generated) expands as many states and finds
// the same walk, conflicts and bound.
TEST(SpaceTimeSearchProperty, LazyMotionChecksDoNotChangeTheFocalSearch) {
  const RobotModel model = point_model();
  const bool ok = rc::check("random roadmaps, static constraints and conflicts", [&] {
    const int n = *rc::gen::inRange(4, 30);
    const uint64_t salt = *rc::gen::inRange<uint64_t>(1, 1u << 30);
    auto mix = [salt](int u, int v, int t0) { return scramble(salt, u, v, t0); };
    auto passes = [&](int u, int v) {
      return u == v || mix(std::min(u, v), std::max(u, v), 0) % 3 != 0;
    };
    Roadmap full(model), pruned(model);
    for (int i = 0; i < n; ++i) {
      full.add_vertex(Config::Constant(2, static_cast<double>(i)));
      pruned.add_vertex(Config::Constant(2, static_cast<double>(i)));
    }
    auto add = [&](int a, int b, int steps) {
      full.add_edge(a, b, steps, 1.0);
      if (passes(a, b)) pruned.add_edge(a, b, steps, 1.0);
    };
    for (int i = 1; i < n; ++i) add(*rc::gen::inRange(0, i), i, *rc::gen::inRange(1, 4));
    const int extra = *rc::gen::inRange(0, 2 * n);
    for (int e = 0; e < extra; ++e) {
      const int a = *rc::gen::inRange(0, n);
      const int b = *rc::gen::inRange(0, n);
      if (a != b) add(a, b, *rc::gen::inRange(1, 4));
    }
    const int goal = *rc::gen::inRange(1, n);
    // The heuristic of the pruned roadmap (admissible on both: the full one's
    // walks that reach the goal obey the constraints only along pruned edges).
    const std::vector<int> h = steps_to_goal(pruned, goal);
    SpaceTimeQuery q = random_query(goal, h);
    q.suboptimality = *rc::gen::element(1.1, 1.5, 2.0);
    q.motion_ok = [&](int u, int v, int, int) { return passes(u, v); };
    q.conflicts = [&](int u, int v, int t0, int) { return static_cast<int>(mix(v, u, t0) % 3); };
    q.roadmap = &pruned;
    const SpaceTimeResult eager = space_time_astar(q);
    q.roadmap = &full;
    const SpaceTimeResult lazy = space_time_astar(q);
    RC_ASSERT(lazy.found == eager.found);
    RC_ASSERT(lazy.expansions == eager.expansions);
    RC_ASSERT(lazy.lower_bound == eager.lower_bound);
    RC_ASSERT(lazy.conflicts == eager.conflicts);
    RC_ASSERT(lazy.path == eager.path);
  });
  EXPECT_TRUE(ok);
}

// Exact A* on random roadmaps, time-dependent constraints, horizons and goal
// holds, against a breadth-first sweep over (vertex, step) written here: the
// earliest arrival is the same, and none is found exactly when the sweep finds
// none by the horizon. (The search prunes states that cannot arrive by
// max_step; this is what may not change.)
TEST(SpaceTimeSearchProperty, ExactSearchFindsTheEarliestArrivalWithinTheHorizon) {
  const RobotModel model = point_model();
  const bool ok = rc::check("random roadmaps, constraints and horizons", [&] {
    const Roadmap rm = random_roadmap(model, 25);
    const int n = rm.num_vertices();
    const int goal = *rc::gen::inRange(1, n);
    const std::vector<int> h = steps_to_goal(rm, goal);
    const uint64_t salt = *rc::gen::inRange<uint64_t>(1, 1u << 30);
    SpaceTimeQuery q = random_query(goal, h);
    q.roadmap = &rm;
    q.max_step = *rc::gen::inRange(0, 40);
    q.motion_ok = [&](int u, int v, int t0, int) { return scramble(salt, u, v, t0) % 4 != 0; };
    const SpaceTimeResult r = space_time_astar(q);
    // The sweep: at[t][v] when some walk obeying the constraints is at v at step t.
    std::vector<std::vector<bool>> at(static_cast<size_t>(q.max_step) + 1,
                                      std::vector<bool>(static_cast<size_t>(n), false));
    at[0][0] = true;
    int earliest = -1;
    for (int t = 0; t <= q.max_step && earliest < 0; ++t) {
      for (int v = 0; v < n; ++v) {
        if (!at[static_cast<size_t>(t)][static_cast<size_t>(v)]) continue;
        if (v == goal && t >= q.goal_hold_from) earliest = t;
        auto reach = [&](int to, int steps) {
          if (t + steps <= q.max_step && q.motion_ok(v, to, t, steps))
            at[static_cast<size_t>(t + steps)][static_cast<size_t>(to)] = true;
        };
        if (q.allow_wait) reach(v, 1);
        for (const RoadmapEdge& e : rm.edges(v)) reach(e.to, e.steps);
      }
    }
    RC_CLASSIFY(earliest >= 0, "arrives in time");
    RC_ASSERT(r.found == (earliest >= 0));
    if (r.found) RC_ASSERT(r.path.back().step == earliest);
  });
  EXPECT_TRUE(ok);
}

// Moving obstacles answer as pairwise FCL checks do: their per-sample boxes
// only filter, on random placements of a planar arm against two box robots
// on random timed tracks.
TEST(TimedObstaclesProperty, BoxFilterGivesThePairwiseAnswer) {
  const Scenario sc = io::load_scenario(example("four-arms.yaml"));
  const Scenario boxes = io::load_scenario(example("crossing-8.yaml"));
  Team arms(sc), crossing(boxes);
  const MountedRobot& arm = *arms.agents()[0].robot;
  const auto box0 = crossing.agents()[0].robot;
  const auto box1 = crossing.agents()[1].robot;
  const bool ok = rc::check("random placements", [&] {
    const Vec3 base = arm.base_pose().xyz;
    auto near = [&](double spread) {
      Config q(2);
      q << base.x() + 0.1 * *rc::gen::inRange(-20, 21) * spread,
          base.y() + 0.1 * *rc::gen::inRange(-20, 21) * spread;
      return q;
    };
    std::vector<Config> t0, t1;
    const int len0 = *rc::gen::inRange(1, 12), len1 = *rc::gen::inRange(1, 12);
    for (int k = 0; k < len0; ++k) t0.push_back(near(1.0));
    for (int k = 0; k < len1; ++k) t1.push_back(near(1.0));
    TimedObstacles moving(10);
    moving.add(box0, t0);
    moving.add(box1, t1);
    Config q(2);
    q << 0.1 * *rc::gen::inRange(-31, 32), 0.1 * *rc::gen::inRange(-25, 26);
    const long k = *rc::gen::inRange(0, 15);
    auto at = [](const std::vector<Config>& t, long i) {
      return t[static_cast<size_t>(std::min<long>(i, static_cast<long>(t.size()) - 1))];
    };
    const bool pairwise =
        robots_collide(arm, q, *box0, at(t0, k)) || robots_collide(arm, q, *box1, at(t1, k));
    RC_CLASSIFY(pairwise, "touching");
    RC_ASSERT(moving.collides(arm, q, k) == pairwise);
    // The last of each track's own samples that touches q (goals never
    // overlap, so no track ends touching a goal).
    long last = -1;
    for (size_t i = 0; i < t0.size(); ++i)
      if (robots_collide(arm, q, *box0, t0[i])) last = std::max(last, static_cast<long>(i));
    for (size_t i = 0; i < t1.size(); ++i)
      if (robots_collide(arm, q, *box1, t1[i])) last = std::max(last, static_cast<long>(i));
    RC_ASSERT(moving.last_collision(arm, q) == last);
  });
  EXPECT_TRUE(ok);
}

}  // namespace
}  // namespace mrmp
