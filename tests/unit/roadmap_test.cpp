// Unit tests of the roadmap layer: NearestNeighbors against brute force, the
// Roadmap graph (edges, union-find components) and the seeded PRM.
#include "mrmp/core/roadmap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <queue>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "mrmp/core/collision.h"
#include "paper_fixtures.h"
#include "test_util.h"

namespace mrmp {
namespace {

using test::box;

using test::cfg;

Workspace room(std::vector<Shape> obstacles) {
  Workspace ws;
  ws.name = "roadmap-test";
  ws.bounds = {Vec3(0, 0, 0), Vec3(10, 10, 1)};
  ws.obstacles = std::move(obstacles);
  return ws;
}

// A few free-standing boxes; nothing splits the room.
std::vector<Shape> clutter() {
  return {box(1, 3, 1, Vec3(3, 4, 0.5)), box(2, 0.5, 1, Vec3(7, 7, 0.5)),
          box(0.6, 0.6, 1, Vec3(6, 2, 0.5), Vec3(0, 0, 0.6))};
}

// A 0.2 m wall across the whole room at x = 5.
std::vector<Shape> full_wall() {
  return {box(0.2, 10, 1, Vec3(5, 5, 0.5))};
}

std::shared_ptr<const RobotModel> shuttle() {
  return std::make_shared<const RobotModel>(
      "shuttle", RobotKind::kHolonomic2d, std::vector<Shape>{box(0.5, 0.5, 0.5, Vec3(0, 0, 0.25))},
      std::vector<Joint>{}, cfg({1, 1}));
}

std::shared_ptr<const RobotModel> agv() {
  return std::make_shared<const RobotModel>("agv", RobotKind::kPlanar,
                                            std::vector<Shape>{box(0.8, 0.4, 0.4, Vec3(0, 0, 0.2))},
                                            std::vector<Joint>{}, cfg({1, 0.5, 2}));
}

struct Planner {
  std::shared_ptr<const CollisionWorld> world;
  std::shared_ptr<const ValidityChecker> checker;
  std::shared_ptr<const MotionValidator> motion;
  std::unique_ptr<Prm> prm;
};

Planner make(const Workspace& ws, std::shared_ptr<const RobotModel> model, uint64_t seed,
             double time_step = 0.1) {
  Planner p;
  p.world = std::make_shared<const CollisionWorld>(ws);
  auto robot = std::make_shared<const MountedRobot>(model, Pose());
  p.checker = std::make_shared<const ValidityChecker>(p.world, robot);
  p.motion = std::make_shared<const MotionValidator>(p.checker,
                                                     default_motion_resolution(*model, *p.world));
  PrmOptions o;
  o.seed = seed;
  o.time_step = time_step;
  o.neighbors = 10;
  p.prm = std::make_unique<Prm>(p.motion, o);
  return p;
}

void expect_identical(const Roadmap& a, const Roadmap& b) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_edges(), b.num_edges());
  EXPECT_EQ(a.num_components(), b.num_components());
  for (int v = 0; v < a.num_vertices(); ++v) {
    ASSERT_TRUE(a.vertex(v) == b.vertex(v))
        << "vertex " << v << ": " << a.vertex(v).transpose() << " vs " << b.vertex(v).transpose();
    const auto& ea = a.edges(v);
    const auto& eb = b.edges(v);
    ASSERT_EQ(ea.size(), eb.size()) << "vertex " << v;
    for (size_t i = 0; i < ea.size(); ++i) {
      EXPECT_EQ(ea[i].to, eb[i].to) << "vertex " << v << " edge " << i;
      EXPECT_EQ(ea[i].steps, eb[i].steps) << "vertex " << v << " edge " << i;
      EXPECT_EQ(ea[i].time, eb[i].time) << "vertex " << v << " edge " << i;
    }
  }
}

// ------------------------------------------------------------ nearest neighbours

// Distance in the documented embedding: each dimension over its velocity bound,
// wrapped angles as (cos, sin) over theirs.
double embedded_distance(const RobotModel& m, const Config& a, const Config& b) {
  double d2 = 0.0;
  for (int i = 0; i < m.dof(); ++i) {
    const double v = m.max_velocity()[i];
    if (m.is_wrapped(i)) {
      const double dc = (std::cos(a[i]) - std::cos(b[i])) / v;
      const double ds = (std::sin(a[i]) - std::sin(b[i])) / v;
      d2 += dc * dc + ds * ds;
    } else {
      const double d = (a[i] - b[i]) / v;
      d2 += d * d;
    }
  }
  return std::sqrt(d2);
}

void check_against_brute_force(const RobotModel& m, const Config& lo, const Config& hi,
                               uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto random_config = [&] {
    Config q(m.dof());
    for (int i = 0; i < m.dof(); ++i) q[i] = lo[i] + u(rng) * (hi[i] - lo[i]);
    return q;
  };
  NearestNeighbors nn(NearestNeighbors::dimensions_of(m));
  std::vector<Config> points;
  for (int i = 0; i < 400; ++i) {
    points.push_back(random_config());
    nn.add(points.back());
  }
  ASSERT_EQ(nn.size(), points.size());
  for (int query = 0; query < 40; ++query) {
    const Config q = random_config();
    const int k = 1 + query % 12;
    std::vector<int> order(points.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int x, int y) {
      return embedded_distance(m, q, points[static_cast<size_t>(x)]) <
             embedded_distance(m, q, points[static_cast<size_t>(y)]);
    });
    order.resize(static_cast<size_t>(k));
    const std::vector<int> got = nn.nearest(q, k);
    EXPECT_EQ(got, order) << to_string(m.kind()) << " query " << query << " k " << k;
  }
}

TEST(NearestNeighbors, MatchesBruteForceHolonomic) {
  // Velocities (1, 2): a 2 m step in y is as near as a 1 m step in x.
  RobotModel m("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, cfg({1, 2}));
  check_against_brute_force(m, cfg({0, 0}), cfg({10, 10}), 7);
}

TEST(NearestNeighbors, MatchesBruteForcePlanarWithWrappedYaw) {
  RobotModel m("p", RobotKind::kPlanar, {box(1, 1, 1)}, {}, cfg({1, 1, 0.5}));
  check_against_brute_force(m, cfg({0, 0, -M_PI}), cfg({3, 3, M_PI}), 8);
}

TEST(NearestNeighbors, MatchesBruteForceFreeFlyer) {
  RobotModel m("f", RobotKind::kFreeFlyer, {box(1, 1, 1)}, {}, cfg({2, 2, 1, 3}));
  check_against_brute_force(m, cfg({0, 0, 0, -M_PI}), cfg({10, 10, 4, M_PI}), 9);
}

TEST(NearestNeighbors, YawNeighboursAcrossPi) {
  // Yaw 3.1 and -3.1 are 0.083 rad apart; yaw 2.0 is 1.1 rad from 3.1.
  RobotModel m("p", RobotKind::kPlanar, {box(1, 1, 1)}, {}, cfg({1, 1, 1}));
  NearestNeighbors nn(NearestNeighbors::dimensions_of(m));
  nn.add(cfg({0, 0, 2.0}));
  nn.add(cfg({0, 0, -3.1}));
  nn.add(cfg({0.5, 0, 3.1}));
  EXPECT_EQ(nn.nearest(cfg({0, 0, 3.1}), 3), (std::vector<int>{1, 2, 0}));
}

TEST(NearestNeighbors, SmallAndEmptyIndex) {
  RobotModel m("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, cfg({1, 1}));
  NearestNeighbors nn(NearestNeighbors::dimensions_of(m));
  EXPECT_EQ(nn.size(), 0u);
  EXPECT_TRUE(nn.nearest(cfg({1, 1}), 3).empty());
  nn.add(cfg({0, 0}));
  nn.add(cfg({5, 0}));
  nn.add(cfg({1, 1}));
  // Asking for more than there are returns all, nearest first: (1,1) at 0.45, (0,0) at 1.80, (5,0)
  // at 3.54.
  EXPECT_EQ(nn.nearest(cfg({1.5, 1.2}), 10), (std::vector<int>{2, 0, 1}));
  EXPECT_TRUE(nn.nearest(cfg({1.5, 1.2}), 0).empty());
  EXPECT_EQ(nn.nearest(cfg({4.9, 0.1}), 1), (std::vector<int>{1}));
}

TEST(NearestNeighbors, DimensionsOfModel) {
  RobotModel m("f", RobotKind::kFreeFlyer, {box(1, 1, 1)}, {}, cfg({2, 4, 1, 0.5}));
  const auto dims = NearestNeighbors::dimensions_of(m);
  ASSERT_EQ(dims.size(), 4u);
  EXPECT_DOUBLE_EQ(dims[0].scale, 0.5);
  EXPECT_DOUBLE_EQ(dims[1].scale, 0.25);
  EXPECT_DOUBLE_EQ(dims[2].scale, 1.0);
  EXPECT_DOUBLE_EQ(dims[3].scale, 2.0);
  EXPECT_FALSE(dims[0].wrapped);
  EXPECT_FALSE(dims[2].wrapped);
  EXPECT_TRUE(dims[3].wrapped);
}

TEST(NearestNeighbors, HandBuiltDimensions) {
  // x scaled by 1, y by 0.1: a 5 m step in y counts as 0.5.
  NearestNeighbors nn({{1.0, false}, {0.1, false}});
  nn.add(cfg({0, 5}));    // 0.5 from the origin
  nn.add(cfg({0.8, 0}));  // 0.8
  nn.add(cfg({0.3, 0}));  // 0.3
  EXPECT_EQ(nn.nearest(cfg({0, 0}), 3), (std::vector<int>{2, 0, 1}));
}

TEST(UniformSample, PureFunctionInsideBox) {
  const Config lo = cfg({-1, 2, -M_PI}), hi = cfg({3, 2.5, M_PI});
  for (uint64_t i = 0; i < 200; ++i) {
    const Config q = uniform_sample(9, i, lo, hi);
    ASSERT_EQ(q.size(), 3);
    EXPECT_TRUE(q == uniform_sample(9, i, lo, hi));
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(q[d], lo[d]);
      EXPECT_LE(q[d], hi[d]);
    }
  }
  EXPECT_FALSE(uniform_sample(9, 0, lo, hi) == uniform_sample(9, 1, lo, hi));
  EXPECT_FALSE(uniform_sample(9, 0, lo, hi) == uniform_sample(10, 0, lo, hi));
  // Spread over the box: the mean of 2000 samples of x in [-1, 3] is near 1 (sd of the mean 0.026).
  double sum = 0;
  for (uint64_t i = 0; i < 2000; ++i) sum += uniform_sample(3, i, lo, hi)[0];
  EXPECT_NEAR(sum / 2000, 1.0, 0.15);
}

// ------------------------------------------------------------ roadmap graph

TEST(Roadmap, EdgesAndComponentsByHand) {
  RobotModel m("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, cfg({1, 1}));
  Roadmap r(m);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(r.add_vertex(cfg({static_cast<double>(i), 0})), i);
  EXPECT_EQ(r.num_vertices(), 5);
  EXPECT_EQ(r.num_components(), 5);
  r.add_edge(0, 1, 10, 1.0);
  r.add_edge(3, 2, 12, 1.15);
  EXPECT_EQ(r.num_edges(), 2);
  EXPECT_EQ(r.num_components(), 3);  // {0, 1}, {2, 3}, {4}
  EXPECT_TRUE(r.has_edge(0, 1));
  EXPECT_TRUE(r.has_edge(1, 0));
  EXPECT_TRUE(r.has_edge(2, 3));
  EXPECT_FALSE(r.has_edge(1, 2));
  EXPECT_TRUE(r.same_component(0, 1));
  EXPECT_TRUE(r.same_component(3, 2));
  EXPECT_FALSE(r.same_component(1, 2));
  EXPECT_FALSE(r.same_component(4, 0));
  ASSERT_EQ(r.edges(2).size(), 1u);
  EXPECT_EQ(r.edges(2)[0].to, 3);
  EXPECT_EQ(r.edges(2)[0].steps, 12);
  EXPECT_DOUBLE_EQ(r.edges(2)[0].time, 1.15);
  r.add_edge(1, 3, 20, 2.0);
  EXPECT_EQ(r.num_components(), 2);  // {0, 1, 2, 3}, {4}
  EXPECT_TRUE(r.same_component(0, 2));
  EXPECT_FALSE(r.same_component(0, 4));
  r.add_edge(0, 2, 20, 2.0);  // a cycle: no merge
  EXPECT_EQ(r.num_components(), 2);
  EXPECT_EQ(r.num_edges(), 4);
  // The roadmap's own index: nearest to (3.9, 0) are 4, then 3.
  EXPECT_EQ(r.nearest(cfg({3.9, 0}), 2), (std::vector<int>{4, 3}));
}

TEST(Roadmap, RemovedEdgesSplitComponentsAndKeepTheOtherEdgesOrder) {
  RobotModel m("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, cfg({1, 1}));
  Roadmap r(m);
  for (int i = 0; i < 4; ++i) r.add_vertex(cfg({static_cast<double>(i), 0}));
  r.add_edge(0, 1, 10, 1.0);
  r.add_edge(1, 2, 10, 1.0, false);
  r.add_edge(1, 3, 10, 1.0, false);
  r.add_edge(2, 3, 10, 1.0);
  EXPECT_EQ(r.num_unchecked_edges(), 2);
  EXPECT_EQ(r.num_components(), 1);
  EXPECT_FALSE(r.edges(1)[1].checked);
  r.mark_checked(3, 1);
  EXPECT_EQ(r.num_unchecked_edges(), 1);
  EXPECT_TRUE(r.edges(1)[2].checked);
  EXPECT_TRUE(r.edges(3)[0].checked);
  const uint64_t before = r.revision();
  r.remove_edge(2, 1);
  EXPECT_GT(r.revision(), before);
  EXPECT_EQ(r.num_edges(), 3);
  EXPECT_EQ(r.num_unchecked_edges(), 0);
  EXPECT_FALSE(r.has_edge(1, 2));
  EXPECT_FALSE(r.has_edge(2, 1));
  ASSERT_EQ(r.edges(1).size(), 2u);
  EXPECT_EQ(r.edges(1)[0].to, 0);  // order kept
  EXPECT_EQ(r.edges(1)[1].to, 3);
  EXPECT_EQ(r.num_components(), 1);  // still {0, 1, 3, 2} through 3
  r.remove_edge(1, 3);
  EXPECT_EQ(r.num_components(), 2);  // {0, 1}, {2, 3}
  EXPECT_TRUE(r.same_component(0, 1));
  EXPECT_TRUE(r.same_component(2, 3));
  EXPECT_FALSE(r.same_component(1, 2));
  r.add_edge(0, 3, 10, 1.0);  // and union-find goes on from the rebuilt components
  EXPECT_EQ(r.num_components(), 1);
  EXPECT_TRUE(r.same_component(1, 2));
}

// restore_edge undoes remove_edge, last removed first: the same adjacency
// lists, edge for edge and in order, the same counts and components.
TEST(Roadmap, RestoredEdgesAreBackWhereTheyWere) {
  RobotModel m("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, cfg({1, 1}));
  Roadmap r(m);
  for (int i = 0; i < 4; ++i) r.add_vertex(cfg({static_cast<double>(i), 0}));
  r.add_edge(0, 1, 10, 1.0);
  r.add_edge(1, 2, 11, 1.1, false);
  r.add_edge(1, 3, 12, 1.2, false);
  r.add_edge(2, 3, 13, 1.3);
  auto lists = [&r] {
    std::vector<std::vector<std::tuple<int, int, double, bool>>> out;
    for (int v = 0; v < r.num_vertices(); ++v) {
      out.emplace_back();
      for (const RoadmapEdge& e : r.edges(v))
        out.back().emplace_back(e.to, e.steps, e.time, e.checked);
    }
    return out;
  };
  const auto before = lists();
  std::vector<RemovedEdge> removed{r.remove_edge(2, 1), r.remove_edge(1, 3), r.remove_edge(0, 3)};
  EXPECT_EQ(removed[2].a, -1);  // no such edge
  EXPECT_EQ(r.num_components(), 2);
  const uint64_t revision = r.revision();
  for (auto it = removed.rbegin(); it != removed.rend(); ++it) r.restore_edge(*it);
  EXPECT_EQ(lists(), before);
  EXPECT_EQ(r.num_edges(), 4);
  EXPECT_EQ(r.num_unchecked_edges(), 2);
  EXPECT_EQ(r.num_components(), 1);
  EXPECT_GT(r.revision(), revision);  // a cache of searches must not outlive it
  // Restored into components that were still whole (no removal since the rebuild).
  removed = {r.remove_edge(0, 1)};
  EXPECT_EQ(r.num_components(), 2);
  r.restore_edge(removed[0]);
  EXPECT_EQ(r.num_components(), 1);
  EXPECT_EQ(lists(), before);
}

// ------------------------------------------------------------ PRM

TEST(Prm, GrowAddsVerticesAndCountsSamples) {
  Planner p = make(room(clutter()), shuttle(), 1);
  EXPECT_EQ(p.prm->roadmap().num_vertices(), 0);
  const int added = p.prm->grow(100);
  EXPECT_GT(added, 0);
  EXPECT_LE(added, 100);
  EXPECT_EQ(p.prm->roadmap().num_vertices(), added);
  EXPECT_EQ(p.prm->samples_drawn(), 100u);
  // The boxes and a 0.25 m margin along the walls block about 15% of the C-space: some
  // samples are rejected.
  EXPECT_LT(added, 100);
  const int more = p.prm->grow(60);
  EXPECT_GT(more, 0);
  EXPECT_EQ(p.prm->roadmap().num_vertices(), added + more);
  EXPECT_EQ(p.prm->samples_drawn(), 160u);
  EXPECT_GT(p.prm->roadmap().num_edges(), 0);
}

TEST(Prm, VerticesAreValidAndInsideCspace) {
  Planner p = make(room(clutter()), agv(), 3);
  p.prm->grow(150);
  const Roadmap& r = p.prm->roadmap();
  ASSERT_GT(r.num_vertices(), 0);
  for (int v = 0; v < r.num_vertices(); ++v) {
    const Config& q = r.vertex(v);
    EXPECT_TRUE(p.checker->is_valid(q)) << q.transpose();
    EXPECT_GE(q[0], 0.0);
    EXPECT_LE(q[0], 10.0);
    EXPECT_GE(q[1], 0.0);
    EXPECT_LE(q[1], 10.0);
    EXPECT_GE(q[2], -M_PI);
    EXPECT_LE(q[2], M_PI);
  }
}

TEST(Prm, StopFunctionHaltsGrowth) {
  Planner p = make(room(clutter()), shuttle(), 1);
  EXPECT_EQ(p.prm->grow(100, [] { return true; }), 0);
  EXPECT_EQ(p.prm->roadmap().num_vertices(), 0);
  int calls = 0;
  const int added = p.prm->grow(100, [&] { return ++calls > 10; });
  EXPECT_EQ(p.prm->samples_drawn(), 10u);
  EXPECT_LE(added, 10);
}

TEST(Prm, SameSeedGivesIdenticalRoadmap) {
  Planner a = make(room(clutter()), shuttle(), 42);
  Planner b = make(room(clutter()), shuttle(), 42);
  a.prm->grow(150);
  b.prm->grow(150);
  ASSERT_GT(a.prm->roadmap().num_edges(), 0);
  expect_identical(a.prm->roadmap(), b.prm->roadmap());
}

TEST(Prm, DifferentSeedGivesDifferentRoadmap) {
  Planner a = make(room(clutter()), shuttle(), 1);
  Planner b = make(room(clutter()), shuttle(), 2);
  a.prm->grow(100);
  b.prm->grow(100);
  const Roadmap& ra = a.prm->roadmap();
  const Roadmap& rb = b.prm->roadmap();
  ASSERT_GT(ra.num_vertices(), 0);
  ASSERT_GT(rb.num_vertices(), 0);
  // Not one vertex in common.
  int shared = 0;
  for (int i = 0; i < ra.num_vertices(); ++i) {
    for (int j = 0; j < rb.num_vertices(); ++j) shared += ra.vertex(i) == rb.vertex(j);
  }
  EXPECT_EQ(shared, 0);
}

TEST(Prm, GrowIsIncremental) {
  // Sample i is a function of (seed, i): 50 + 50 samples build the roadmap that 100 do.
  Planner a = make(room(clutter()), shuttle(), 7);
  Planner b = make(room(clutter()), shuttle(), 7);
  a.prm->grow(50);
  a.prm->grow(50);
  b.prm->grow(100);
  EXPECT_EQ(a.prm->samples_drawn(), b.prm->samples_drawn());
  expect_identical(a.prm->roadmap(), b.prm->roadmap());
  // And in uneven pieces.
  Planner c = make(room(clutter()), shuttle(), 7);
  c.prm->grow(1);
  c.prm->grow(33);
  c.prm->grow(66);
  expect_identical(c.prm->roadmap(), b.prm->roadmap());
}

TEST(Prm, EdgeStepsAreCeilOfMotionTime) {
  // Planar model with velocities (1, 0.5, 2): motion time computed here independently,
  // the yaw difference taken the short way with std::remainder.
  for (double dt : {0.1, 0.25}) {
    Planner p = make(room(clutter()), agv(), 5, dt);
    p.prm->grow(120);
    const Roadmap& r = p.prm->roadmap();
    ASSERT_GT(r.num_edges(), 0);
    for (int v = 0; v < r.num_vertices(); ++v) {
      for (const RoadmapEdge& e : r.edges(v)) {
        const Config& a = r.vertex(v);
        const Config& b = r.vertex(e.to);
        const double t = std::max({std::abs(b[0] - a[0]) / 1.0, std::abs(b[1] - a[1]) / 0.5,
                                   std::abs(std::remainder(b[2] - a[2], 2 * M_PI)) / 2.0});
        EXPECT_NEAR(e.time, t, 1e-9);
        const double ratio = t / dt;
        const double nearest_int = std::round(ratio);
        // ceil, except that a ratio within rounding noise of a whole number is that number.
        const int expected =
            std::max(1, static_cast<int>(std::abs(ratio - nearest_int) < 1e-6 ? nearest_int
                                                                              : std::ceil(ratio)));
        EXPECT_EQ(e.steps, expected)
            << "edge " << v << "-" << e.to << " time " << t << " dt " << dt;
        EXPECT_GE(e.steps, 1);
        EXPECT_LE(e.time, e.steps * dt + 1e-9);
        EXPECT_EQ(p.prm->steps_for(a, b), e.steps);
      }
    }
  }
}

TEST(Prm, StepsForShortAndExactSegments) {
  Planner p = make(room({}), shuttle(), 1, 0.1);
  // 1 cm at 1 m/s is 0.01 s: still one step.
  EXPECT_EQ(p.prm->steps_for(cfg({1, 1}), cfg({1.01, 1})), 1);
  EXPECT_EQ(p.prm->steps_for(cfg({1, 1}), cfg({1, 1})), 1);
  // 0.35 s is 3.5 steps: 4.
  EXPECT_EQ(p.prm->steps_for(cfg({1, 1}), cfg({1.35, 1.2})), 4);
  // 2.05 s: 20.5 steps -> 21.
  EXPECT_EQ(p.prm->steps_for(cfg({1, 1}), cfg({1, 3.05})), 21);
}

// Found by tests/fuzz (snapshot target): far-apart configurations (or a tiny
// time step) made steps_for's double-to-int conversion overflow (UB).
TEST(Prm, StepsForSaturatesAndNoEdgeIsThatLong) {
  Planner p = make(room({}), shuttle(), 1, 0.1);
  EXPECT_EQ(p.prm->steps_for(cfg({1, 1}), cfg({1, 1.61582e+151})), kMaxEdgeSteps);
  EXPECT_EQ(p.prm->steps_for(cfg({1, 1}), cfg({1, 1 + 0.1 * (kMaxEdgeSteps - 1)})),
            kMaxEdgeSteps - 1);

  // 1e-9 s steps: a metre takes 1e9 of them, so the roadmap has vertices but no edges.
  Planner tiny = make(room({}), shuttle(), 1, 1e-9);
  EXPECT_EQ(tiny.prm->steps_for(cfg({1, 1}), cfg({2, 1})), kMaxEdgeSteps);
  tiny.prm->grow(20);
  EXPECT_GT(tiny.prm->roadmap().num_vertices(), 0);
  EXPECT_EQ(tiny.prm->roadmap().num_edges(), 0);
}

TEST(Prm, EdgesAreSymmetricAndSimple) {
  Planner p = make(room(clutter()), shuttle(), 11);
  p.prm->grow(150);
  const Roadmap& r = p.prm->roadmap();
  long half_edges = 0;
  for (int v = 0; v < r.num_vertices(); ++v) {
    std::vector<int> seen;
    for (const RoadmapEdge& e : r.edges(v)) {
      ++half_edges;
      EXPECT_NE(e.to, v) << "self loop at " << v;
      EXPECT_TRUE(std::find(seen.begin(), seen.end(), e.to) == seen.end())
          << "duplicate edge " << v << "-" << e.to;
      seen.push_back(e.to);
      ASSERT_GE(e.to, 0);
      ASSERT_LT(e.to, r.num_vertices());
      int reverse = 0;
      for (const RoadmapEdge& back : r.edges(e.to)) {
        if (back.to == v) {
          ++reverse;
          EXPECT_EQ(back.steps, e.steps);
          EXPECT_EQ(back.time, e.time);
        }
      }
      EXPECT_EQ(reverse, 1) << "edge " << v << "-" << e.to;
      EXPECT_TRUE(r.has_edge(e.to, v));
    }
  }
  EXPECT_EQ(half_edges, 2 * r.num_edges());
}

// Components by breadth-first search over the adjacency lists.
std::vector<int> bfs_components(const Roadmap& r, int* count) {
  std::vector<int> label(static_cast<size_t>(r.num_vertices()), -1);
  *count = 0;
  for (int s = 0; s < r.num_vertices(); ++s) {
    if (label[static_cast<size_t>(s)] >= 0) continue;
    std::queue<int> q;
    q.push(s);
    label[static_cast<size_t>(s)] = *count;
    while (!q.empty()) {
      const int v = q.front();
      q.pop();
      for (const RoadmapEdge& e : r.edges(v)) {
        if (label[static_cast<size_t>(e.to)] < 0) {
          label[static_cast<size_t>(e.to)] = *count;
          q.push(e.to);
        }
      }
    }
    ++*count;
  }
  return label;
}

TEST(Prm, FullWallSplitsRoadmap) {
  Planner p = make(room(full_wall()), shuttle(), 1);
  p.prm->grow(200);
  const auto start = p.prm->connect(cfg({2, 5}));
  const auto goal = p.prm->connect(cfg({8, 5}));
  ASSERT_TRUE(start.has_value());
  ASSERT_TRUE(goal.has_value());
  const Roadmap& r = p.prm->roadmap();
  EXPECT_FALSE(r.same_component(*start, *goal));
  EXPECT_GE(r.num_components(), 2);
  // No edge crosses the wall (x in [4.9, 5.1], so robot centres are below 4.65 or above 5.35).
  for (int v = 0; v < r.num_vertices(); ++v) {
    for (const RoadmapEdge& e : r.edges(v)) {
      EXPECT_EQ(r.vertex(v)[0] < 5.0, r.vertex(e.to)[0] < 5.0) << "edge " << v << "-" << e.to;
    }
  }
  int count = 0;
  const std::vector<int> label = bfs_components(r, &count);
  EXPECT_EQ(r.num_components(), count);
  EXPECT_NE(label[static_cast<size_t>(*start)], label[static_cast<size_t>(*goal)]);
}

TEST(Prm, OpenWorkspaceConnectsStartAndGoal) {
  Planner p = make(room({}), shuttle(), 1);
  p.prm->grow(200);
  const auto start = p.prm->connect(cfg({2, 5}));
  const auto goal = p.prm->connect(cfg({8, 5}));
  ASSERT_TRUE(start.has_value());
  ASSERT_TRUE(goal.has_value());
  const Roadmap& r = p.prm->roadmap();
  EXPECT_TRUE(r.same_component(*start, *goal));
  // Union-find agrees with a search over the edges, pair by pair.
  int count = 0;
  const std::vector<int> label = bfs_components(r, &count);
  EXPECT_EQ(r.num_components(), count);
  for (int a = 0; a < r.num_vertices(); a += 7) {
    for (int b = 0; b < r.num_vertices(); b += 5) {
      EXPECT_EQ(r.same_component(a, b),
                label[static_cast<size_t>(a)] == label[static_cast<size_t>(b)]);
    }
  }
}

TEST(Prm, ComponentsAgreeWithSearchAmongObstacles) {
  Planner p = make(room(clutter()), agv(), 13);
  p.prm->grow(80);  // sparse enough to leave several components
  const Roadmap& r = p.prm->roadmap();
  int count = 0;
  const std::vector<int> label = bfs_components(r, &count);
  EXPECT_EQ(r.num_components(), count);
  for (int a = 0; a < r.num_vertices(); ++a) {
    for (int b = a + 1; b < r.num_vertices(); ++b) {
      ASSERT_EQ(r.same_component(a, b),
                label[static_cast<size_t>(a)] == label[static_cast<size_t>(b)])
          << a << " " << b;
    }
  }
}

TEST(Prm, ConnectReturnsExistingVertex) {
  Planner p = make(room(clutter()), agv(), 17);
  p.prm->grow(100);
  const Roadmap& r = p.prm->roadmap();
  ASSERT_GT(r.num_vertices(), 10);
  const int n = r.num_vertices();
  const long edges = r.num_edges();
  for (int v : {0, 3, n / 2, n - 1}) {
    const Config q = r.vertex(v);
    EXPECT_EQ(p.prm->connect(q), std::optional<int>(v));
    // The same heading written a full turn away is the same vertex.
    Config turned = q;
    turned[2] += 2 * M_PI;
    EXPECT_EQ(p.prm->connect(turned), std::optional<int>(v));
  }
  EXPECT_EQ(r.num_vertices(), n);
  EXPECT_EQ(r.num_edges(), edges);
}

TEST(Prm, ConnectRejectsInvalidConfigs) {
  Planner p = make(room(full_wall()), shuttle(), 1);
  p.prm->grow(50);
  const int n = p.prm->roadmap().num_vertices();
  EXPECT_FALSE(p.prm->connect(cfg({5, 5})).has_value());    // inside the wall
  EXPECT_FALSE(p.prm->connect(cfg({0.1, 5})).has_value());  // box pokes out of the room
  EXPECT_FALSE(p.prm->connect(cfg({-1, 5})).has_value());   // outside the C-space
  EXPECT_FALSE(p.prm->connect(cfg({std::numeric_limits<double>::quiet_NaN(), 5})).has_value());
  EXPECT_FALSE(p.prm->connect(cfg({2, 5, 0})).has_value());  // wrong dimension
  EXPECT_EQ(p.prm->roadmap().num_vertices(), n);
}

TEST(Prm, ConnectAddsNewVertexLinkedToNeighbours) {
  // Open room: every straight segment between valid configurations is free, so a new
  // vertex is linked to each of its k = 10 nearest vertices.
  Planner p = make(room({}), shuttle(), 1);
  p.prm->grow(60);
  const int n = p.prm->roadmap().num_vertices();
  ASSERT_GT(n, 10);
  const auto id = p.prm->connect(cfg({5.123, 4.321}));
  ASSERT_TRUE(id.has_value());
  EXPECT_EQ(*id, n);
  const Roadmap& r = p.prm->roadmap();
  EXPECT_EQ(r.num_vertices(), n + 1);
  EXPECT_TRUE(r.vertex(*id) == cfg({5.123, 4.321}));
  EXPECT_EQ(r.edges(*id).size(), 10u);
  // Its edges go to its 10 nearest vertices.
  std::vector<int> nearest = r.nearest(cfg({5.123, 4.321}), 11);
  nearest.erase(std::remove(nearest.begin(), nearest.end(), *id), nearest.end());
  for (int u : nearest) EXPECT_TRUE(r.has_edge(*id, u)) << u;
}

TEST(Prm, GrowForAddsVertices) {
  Planner p = make(room(clutter()), shuttle(), 1);
  const auto t0 = std::chrono::steady_clock::now();
  const int added = p.prm->grow_for(0.2);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(added, 0);
  EXPECT_EQ(p.prm->roadmap().num_vertices(), added);
  EXPECT_GT(p.prm->samples_drawn(), 0u);
  EXPECT_GE(elapsed, 0.2);
  // Stopped at once: nothing more.
  EXPECT_EQ(p.prm->grow_for(0.2, [] { return true; }), 0);
  EXPECT_EQ(p.prm->roadmap().num_vertices(), added);
}

TEST(Prm, EveryEdgeAmongObstaclesIsCollisionFree) {
  Planner p = make(room(clutter()), agv(), 19);
  p.prm->grow(150);
  const Roadmap& r = p.prm->roadmap();
  const RobotModel& m = p.prm->model();
  ASSERT_GT(r.num_edges(), 50);
  for (int v = 0; v < r.num_vertices(); ++v) {
    ASSERT_TRUE(p.checker->is_valid(r.vertex(v)));
    for (const RoadmapEdge& e : r.edges(v)) {
      if (e.to < v) continue;
      const Config& a = r.vertex(v);
      const Config& b = r.vertex(e.to);
      EXPECT_TRUE(p.motion->check_motion(a, b, e.steps)) << v << "-" << e.to;
      EXPECT_TRUE(p.motion->check_motion(b, a, e.steps)) << e.to << "-" << v;
      // The instants at which plans are validated: every tenth of a time step.
      const int sub = 10 * e.steps;
      for (int i = 1; i < sub; ++i) {
        ASSERT_TRUE(p.checker->is_valid(m.interpolate(a, b, static_cast<double>(i) / sub)))
            << "edge " << v << "-" << e.to << " at " << i << "/" << sub;
      }
    }
  }
}

// ------------------------------------------------------------ clearance-certified edge checks

// Thirty boxes (half of them turned), eight spheres and eight cylinders of
// 5-60 cm in the 10 x 10 x 1 m room, none within `keep_clear` of its centre:
// many edges graze something.
std::vector<Shape> dense_clutter(uint64_t seed, double keep_clear = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xy(0.5, 9.5), size(0.05, 0.6), turn(-M_PI, M_PI);
  std::vector<Shape> obstacles;
  for (int i = 0; i < 46; ++i) {
    const Vec3 at(xy(rng), xy(rng), 0.5);
    const double sx = size(rng), sy = size(rng), yaw = i % 2 ? turn(rng) : 0.0;
    if ((at - Vec3(5, 5, 0.5)).norm() < keep_clear) continue;
    if (i < 30) {
      obstacles.push_back(box(sx, sy, 1, at, Vec3(0, 0, yaw)));
    } else if (i < 38) {
      obstacles.push_back(test::sphere(sx, Vec3(at.x(), at.y(), 0.3)));
    } else {
      obstacles.push_back(test::cylinder(0.5 * sx, 1, at));
    }
  }
  return obstacles;
}

std::shared_ptr<const RobotModel> drone() {
  return std::make_shared<const RobotModel>(
      "drone", RobotKind::kFreeFlyer,
      std::vector<Shape>{box(0.4, 0.2, 0.1), test::sphere(0.1, Vec3(0.3, 0, 0))},
      std::vector<Joint>{}, cfg({1, 1, 0.5, 2}));
}

// A post with a slewing 2 m boom and a 0.5 m link hanging from its end.
std::shared_ptr<const RobotModel> crane() {
  Joint j0;
  j0.origin.xyz = Vec3(0, 0, 0.6);
  j0.axis = Vec3::UnitZ();
  j0.lower = -3.0;
  j0.upper = 3.0;
  j0.link = {box(2.0, 0.1, 0.1, Vec3(1.0, 0, 0))};
  Joint j1;
  j1.origin.xyz = Vec3(2.0, 0, 0);
  j1.axis = Vec3::UnitY();
  j1.lower = -1.5;
  j1.upper = 1.5;
  j1.link = {box(0.1, 0.1, 0.5, Vec3(0, 0, -0.25))};
  return std::make_shared<const RobotModel>(
      "crane", RobotKind::kSerialChain, std::vector<Shape>{box(0.3, 0.3, 0.5, Vec3(0, 0, 0.25))},
      std::vector<Joint>{j0, j1}, cfg({1, 1}));
}

// Random edges between valid configurations, short (as a PRM's) and long,
// timed and not: check_edge's verdict, with certificates and without, is
// check_motion's.
void expect_same_verdicts(std::shared_ptr<const RobotModel> model, const Pose& base,
                          const Workspace& ws, uint64_t seed) {
  SCOPED_TRACE(model->name() + " seed " + std::to_string(seed));
  const auto world = std::make_shared<const CollisionWorld>(ws);
  const auto robot = std::make_shared<const MountedRobot>(model, base);
  const auto checker = std::make_shared<const ValidityChecker>(world, robot);
  const MotionValidator motion(checker, default_motion_resolution(*model, *world));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto random_config = [&] {
    Config q(model->dof());
    for (int i = 0; i < q.size(); ++i)
      q[i] = checker->lower()[i] + u(rng) * (checker->upper()[i] - checker->lower()[i]);
    return q;
  };
  int free = 0, blocked = 0;
  for (int e = 0; e < 5000 && free + blocked < 600; ++e) {
    const Config a = random_config();
    Config b = random_config();
    if (e % 4 != 0) b = model->interpolate(a, b, 0.3 * u(rng) * u(rng));
    if (!checker->is_valid(a) || !checker->is_valid(b)) continue;
    const int steps = e % 3 == 0 ? 0 : 1 + static_cast<int>(20 * u(rng));
    const bool expected = motion.check_motion(a, b, steps);
    EXPECT_EQ(check_edge(motion, a, b, steps), expected)
        << "a = " << a.transpose() << ", b = " << b.transpose() << ", steps " << steps;
    EXPECT_EQ(check_edge(motion, b, a, steps), motion.check_motion(b, a, steps))
        << "b = " << b.transpose() << ", a = " << a.transpose() << ", steps " << steps;
    EXPECT_EQ(check_edge(motion, a, b, steps, false), expected);
    if (expected) {
      ++free;
    } else {
      ++blocked;
    }
  }
  // Both verdicts, often, or the comparison means little.
  EXPECT_GT(free, 50);
  EXPECT_GT(blocked, 50);
}

// Lazy PRM: the same samples and the same candidate edges, unchecked; once
// every edge is checked, the roadmap is the eager one, edge for edge and in
// the same adjacency order.
TEST(LazyPrm, EveryEdgeCheckedIsTheEagerRoadmap) {
  Planner eager = make(room(clutter()), agv(), 19);
  Planner lazy = make(room(clutter()), agv(), 19);
  lazy.prm->set_lazy_edges(true);
  eager.prm->grow(150);
  lazy.prm->grow(150);
  const Roadmap& e = eager.prm->roadmap();
  const Roadmap& l = lazy.prm->roadmap();
  ASSERT_EQ(l.num_vertices(), e.num_vertices());
  EXPECT_EQ(l.num_unchecked_edges(), l.num_edges());
  ASSERT_GT(l.num_edges(), e.num_edges());  // the clutter blocks some candidates
  const long candidates = l.num_edges();
  const long removed = lazy.prm->check_all_edges();
  EXPECT_EQ(removed, candidates - e.num_edges());
  EXPECT_EQ(l.num_unchecked_edges(), 0);
  expect_identical(e, l);
  for (int v = 0; v < l.num_vertices(); ++v) {
    for (const RoadmapEdge& x : l.edges(v)) EXPECT_TRUE(x.checked);
  }
}

// A walk across the wall uses unchecked edges that fail: check_walk removes
// them, and once no walk is left the components split as the eager roadmap's.
TEST(LazyPrm, CheckWalkRemovesFailingEdgesUntilTheWallSplitsTheRoadmap) {
  Planner p = make(room(full_wall()), shuttle(), 1);
  p.prm->set_lazy_edges(true);
  p.prm->grow(200);
  const int start = *p.prm->connect(cfg({2, 5}));
  const int goal = *p.prm->connect(cfg({8, 5}));
  const Roadmap& r = p.prm->roadmap();
  EXPECT_TRUE(r.same_component(start, goal));  // unchecked edges cross the wall
  EXPECT_GE(p.prm->steps_to(goal)->steps[static_cast<size_t>(start)], 0);
  int walks = 0;
  for (;; ++walks) {
    ASSERT_LT(walks, 10000);
    // Breadth-first walk from start to goal over the current edges.
    std::vector<int> parent(static_cast<size_t>(r.num_vertices()), -1);
    std::queue<int> q;
    parent[static_cast<size_t>(start)] = start;
    q.push(start);
    while (!q.empty()) {
      const int v = q.front();
      q.pop();
      for (const RoadmapEdge& e : r.edges(v)) {
        if (parent[static_cast<size_t>(e.to)] < 0) {
          parent[static_cast<size_t>(e.to)] = v;
          q.push(e.to);
        }
      }
    }
    if (parent[static_cast<size_t>(goal)] < 0) break;
    std::vector<int> walk{goal};
    while (walk.back() != start) walk.push_back(parent[static_cast<size_t>(walk.back())]);
    std::reverse(walk.begin(), walk.end());
    // Every walk from one side to the other crosses the wall somewhere.
    ASSERT_FALSE(p.prm->check_walk(walk)) << "a walk through the wall passed its checks";
  }
  EXPECT_GT(walks, 0);
  EXPECT_FALSE(r.same_component(start, goal));
  EXPECT_LT(p.prm->steps_to(goal)->steps[static_cast<size_t>(start)], 0);
  int count = 0;
  bfs_components(r, &count);
  EXPECT_EQ(r.num_components(), count);
  // Every edge checked and kept is free; none crosses the wall.
  for (int v = 0; v < r.num_vertices(); ++v) {
    for (const RoadmapEdge& e : r.edges(v)) {
      if (!e.checked) continue;
      EXPECT_TRUE(p.motion->check_motion(r.vertex(v), r.vertex(e.to), e.steps));
      EXPECT_EQ(r.vertex(v)[0] < 5.0, r.vertex(e.to)[0] < 5.0) << "edge " << v << "-" << e.to;
    }
  }
}

// Found by tests/fuzz (snapshot target): a restored vertex far outside the
// bounds made the sample count's double-to-long conversion overflow (UB) in
// check_motion during revalidation; check_edge computes it the same way.
TEST(CheckEdge, MotionsTooLongToSampleAreInvalid) {
  Planner p = make(room({}), shuttle(), 1, 0.1);
  const Config a = cfg({1, 1});
  for (const Config& far : {cfg({1, 9.58304e+38}), cfg({1, HUGE_VAL}), cfg({1, std::nan("")})}) {
    EXPECT_FALSE(p.motion->check_motion(a, far));
    EXPECT_FALSE(check_edge(*p.motion, a, far, 1, true));
    EXPECT_FALSE(check_edge(*p.motion, a, far, 1, false));
  }
  // Ten configurations a step: past kMaxMotionChecks, refused before any is sampled.
  const int too_many = static_cast<int>(kMaxMotionChecks / 10) + 1;
  EXPECT_FALSE(p.motion->check_motion(a, cfg({2, 1}), too_many));
  EXPECT_FALSE(check_edge(*p.motion, a, cfg({2, 1}), too_many, true));
  EXPECT_TRUE(p.motion->check_motion(a, cfg({2, 1}), 10));
  EXPECT_TRUE(check_edge(*p.motion, a, cfg({2, 1}), 10, true));
}

TEST(CheckEdge, SameVerdictAsCheckMotionOnRandomEdges) {
  for (uint64_t seed : {3, 4}) {
    expect_same_verdicts(shuttle(), Pose(), room(dense_clutter(seed)), seed);
    expect_same_verdicts(agv(), Pose(), room(dense_clutter(seed)), seed);
    Pose up;
    up.xyz = Vec3(0, 0, 0.2);
    expect_same_verdicts(drone(), up, room(dense_clutter(seed)), seed);
  }
}

TEST(CheckEdge, SameVerdictForSerialChainAmongObstacles) {
  // The crane stands at the room's centre, nothing within 0.5 m of its post.
  Pose base;
  base.xyz = Vec3(5, 5, 0);
  for (uint64_t seed : {11, 12, 13})
    expect_same_verdicts(crane(), base, room(dense_clutter(seed, 0.5)), seed);
}

TEST(CheckEdge, SameVerdictForArmsReachingPastTheBounds) {
  // Scenario II's arms among no obstacles: the workspace bounds block the
  // edges that swing an arm out past them, and the pedestal rests on the floor
  // (the certificates leave that fixed shape out of the gap to the bounds).
  // The bounds are drawn in to 1.2 m around each base (the arm reaches
  // 1.8 m), so that they block often.
  const Scenario sc = test::paper_fixture("arms-4");
  for (const Agent& a : {sc.agents[0], sc.agents[1]}) {
    Workspace ws = sc.workspace;
    ws.bounds.min.head<2>() = a.base.xyz.head<2>() - Eigen::Vector2d(1.2, 1.2);
    ws.bounds.max.head<2>() = a.base.xyz.head<2>() + Eigen::Vector2d(1.2, 1.2);
    for (uint64_t seed : {31, 32})
      expect_same_verdicts(sc.robot_models.at(a.model), a.base, ws, seed);
  }
}

TEST(CheckEdge, SameVerdictWhenGrazingAFace) {
  // The shuttle (0.5 m) passes a wall face at x = 5 with a gap of a micrometre
  // to five centimetres, or overlapping it by as little: at and around the
  // certificates' 1 mm margin.
  const auto world =
      std::make_shared<const CollisionWorld>(room({box(1, 4, 1, Vec3(5.5, 5, 0.5))}));
  const auto robot = std::make_shared<const MountedRobot>(shuttle(), Pose());
  const auto checker = std::make_shared<const ValidityChecker>(world, robot);
  const MotionValidator motion(checker, 0.05);
  int checked = 0;
  for (double gap : {-1e-3, -1e-5, 0.0, 1e-6, 1e-5, 5e-4, 1e-3, 1.5e-3, 2e-3, 1e-2, 5e-2}) {
    const double x = 5 - 0.25 - gap;
    // Along the face, and from afar to a point beside it.
    const std::pair<Config, Config> edges[] = {
        {cfg({x, 1}), cfg({x, 9})}, {cfg({1, 1}), cfg({x, 5})}, {cfg({x, 2.5}), cfg({x, 7.5})}};
    for (const auto& [a, b] : edges) {
      if (!checker->is_valid(a) || !checker->is_valid(b)) continue;
      for (int steps : {0, 3, 80}) {
        EXPECT_EQ(check_edge(motion, a, b, steps), motion.check_motion(a, b, steps))
            << "gap " << gap << ", a = " << a.transpose() << ", b = " << b.transpose();
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40);
}

TEST(Prm, ClearanceCertificatesKeepTheRoadmap) {
  for (uint64_t seed : {21, 22}) {
    Planner with = make(room(dense_clutter(seed)), agv(), seed);
    Planner without = make(room(dense_clutter(seed)), agv(), seed);
    PrmOptions o = without.prm->options();
    o.clearance_certificates = false;
    without.prm = std::make_unique<Prm>(without.motion, o);
    ASSERT_TRUE(with.prm->options().clearance_certificates);
    with.prm->grow(400);
    without.prm->grow(400);
    EXPECT_GT(with.prm->roadmap().num_edges(), 300);
    expect_identical(with.prm->roadmap(), without.prm->roadmap());
  }
}

}  // namespace
}  // namespace mrmp
