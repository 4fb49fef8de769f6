// ConflictDetector: the broadphase answer (earliest conflict, ties to the
// lowest pair, and the count of conflicting pairs) equals the brute-force one.
#include "mrmp/core/conflict_detection.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "test_util.h"

namespace mrmp {
namespace {

using test::box;
using test::cfg;

std::shared_ptr<const MountedRobot> holonomic_box(double side = 0.5) {
  auto model = std::make_shared<const RobotModel>(
      "box", RobotKind::kHolonomic2d, std::vector<Shape>{box(side, side, 0.5, Vec3(0, 0, 0.25))},
      std::vector<Joint>{}, Eigen::Vector2d(1.0, 1.0));
  return std::make_shared<const MountedRobot>(model, Pose{});
}

std::shared_ptr<const MountedRobot> planar_robot(double sx, double sy, bool two_shapes) {
  // Reserved, not brace-initialised then grown: GCC 12 at -O3 (Release) sees
  // the reallocation as an out-of-bounds read (-Warray-bounds, a false positive).
  std::vector<Shape> shapes;
  shapes.reserve(2);
  shapes.push_back(box(sx, sy, 0.4, Vec3(0, 0, 0.2)));
  if (two_shapes) shapes.push_back(box(0.2, 0.2, 0.2, Vec3(sx * 0.5, 0, 0.5)));
  auto model = std::make_shared<const RobotModel>("agv", RobotKind::kPlanar, shapes,
                                                  std::vector<Joint>{}, Eigen::Vector3d(1, 1, 1.5));
  return std::make_shared<const MountedRobot>(model, Pose{});
}

// Straight-line samples from a to b over `n` sub-steps.
std::vector<Config> line(const RobotModel& m, const Config& a, const Config& b, long n) {
  std::vector<Config> s;
  for (long k = 0; k <= n; ++k)
    s.push_back(m.interpolate(a, b, static_cast<double>(k) / static_cast<double>(n)));
  return s;
}

std::vector<const std::vector<Config>*> pointers(const std::vector<std::vector<Config>>& paths) {
  std::vector<const std::vector<Config>*> p;
  for (const auto& s : paths) p.push_back(&s);
  return p;
}

// Pairs that collide at some sub-step, the reference for the count.
long count_brute_force(const std::vector<std::shared_ptr<const MountedRobot>>& robots,
                       const std::vector<std::vector<Config>>& paths) {
  size_t last = 0;
  for (const auto& p : paths) last = std::max(last, p.size() - 1);
  const auto at = [](const std::vector<Config>& p, size_t k) -> const Config& {
    return p[std::min(k, p.size() - 1)];
  };
  long count = 0;
  for (size_t i = 0; i < robots.size(); ++i) {
    for (size_t j = i + 1; j < robots.size(); ++j) {
      for (size_t k = 0; k <= last; ++k) {
        if (robots_collide(*robots[i], at(paths[i], k), *robots[j], at(paths[j], k))) {
          ++count;
          break;
        }
      }
    }
  }
  return count;
}

void expect_same(const std::optional<TeamConflict>& a, const std::optional<TeamConflict>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  EXPECT_EQ(a->i, b->i);
  EXPECT_EQ(a->j, b->j);
  EXPECT_EQ(a->substep, b->substep);
}

TEST(ConflictDetection, HeadOnSwapConflictsAtTheFirstTouch) {
  const auto r = holonomic_box();
  const RobotModel& m = r->model();
  // Two 0.5 m boxes 4 m apart swap places in 20 sub-steps: they touch when
  // their centres are 0.5 m apart, at sub-step 9 (0.2 m per sub-step each).
  std::vector<std::vector<Config>> paths{line(m, cfg({1, 1}), cfg({5, 1}), 20),
                                         line(m, cfg({5, 1}), cfg({1, 1}), 20)};
  ConflictDetector d({r, r}, 10);
  long pairs = 0;
  const auto c = d.first_conflict(pointers(paths), &pairs);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->i, 0u);
  EXPECT_EQ(c->j, 1u);
  EXPECT_EQ(c->substep, 9);
  EXPECT_EQ(pairs, 1);
  expect_same(d.first_conflict(pointers(paths)), d.first_conflict_brute_force(pointers(paths)));
}

TEST(ConflictDetection, ParallelLanesDoNotConflict) {
  const auto r = holonomic_box();
  const RobotModel& m = r->model();
  // 0.1 m gaps: the step boxes overlap, the robots never touch.
  std::vector<std::vector<Config>> paths{line(m, cfg({0, 0}), cfg({8, 0}), 80),
                                         line(m, cfg({0, 0.6}), cfg({8, 0.6}), 80),
                                         line(m, cfg({8, 1.2}), cfg({0, 1.2}), 80)};
  ConflictDetector d({r, r, r}, 10);
  long pairs = -1;
  EXPECT_FALSE(d.first_conflict(pointers(paths), &pairs).has_value());
  EXPECT_EQ(pairs, 0);
  EXPECT_FALSE(d.first_conflict_brute_force(pointers(paths)).has_value());
}

TEST(ConflictDetection, TiesGoToTheLowestPair) {
  const auto r = holonomic_box();
  const RobotModel& m = r->model();
  // Pairs (1, 2) and (0, 3) collide at the same sub-step; (0, 3) wins.
  std::vector<std::vector<Config>> paths{
      line(m, cfg({0, 0}), cfg({4, 0}), 20), line(m, cfg({0, 5}), cfg({4, 5}), 20),
      line(m, cfg({8, 5}), cfg({4, 5}), 20), line(m, cfg({8, 0}), cfg({4, 0}), 20)};
  ConflictDetector d({r, r, r, r}, 10);
  long pairs = 0;
  const auto c = d.first_conflict(pointers(paths), &pairs);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->i, 0u);
  EXPECT_EQ(c->j, 3u);
  EXPECT_EQ(pairs, 2);
  expect_same(c, d.first_conflict_brute_force(pointers(paths)));
}

TEST(ConflictDetection, AgentsRestAtTheirGoals) {
  const auto r = holonomic_box();
  const RobotModel& m = r->model();
  // Agent 0 arrives at (3, 0) after 5 sub-steps and stays; agent 1 runs into it later.
  std::vector<std::vector<Config>> paths{line(m, cfg({2, 0}), cfg({3, 0}), 5),
                                         line(m, cfg({3, 4}), cfg({3, 0}), 40)};
  ConflictDetector d({r, r}, 10);
  const auto c = d.first_conflict(pointers(paths));
  ASSERT_TRUE(c.has_value());
  EXPECT_GT(c->substep, 5);
  expect_same(c, d.first_conflict_brute_force(pointers(paths)));
}

// Random teams of planar robots (some with two shapes, turning while they
// move) and holonomic ones, on random multi-segment paths of different
// lengths in a small room. Segments last whole steps, as roadmap edges do:
// the step boxes assume straight motion within a step.
TEST(ConflictDetection, BroadphaseEqualsBruteForceOnRandomTeams) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(0.0, 6.0), yaw(-M_PI, M_PI), size(0.2, 0.9);
  std::uniform_int_distribution<int> agents(2, 7), segments(1, 4), steps(1, 3);
  int with_conflict = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = agents(rng);
    std::vector<std::shared_ptr<const MountedRobot>> robots;
    std::vector<std::vector<Config>> paths;
    for (int a = 0; a < n; ++a) {
      // Every third agent is holonomic: its boxes are translated, not recomputed.
      const bool holonomic = a % 3 == 1;
      robots.push_back(holonomic ? holonomic_box(size(rng))
                                 : planar_robot(size(rng), size(rng), a % 3 == 0));
      const RobotModel& m = robots.back()->model();
      const auto waypoint = [&] {
        return holonomic ? cfg({pos(rng), pos(rng)}) : cfg({pos(rng), pos(rng), yaw(rng)});
      };
      std::vector<Config> p{waypoint()};
      for (int s = segments(rng); s > 0; --s) {
        const Config from = p.back();
        const auto seg = line(m, from, waypoint(), 10L * steps(rng));
        p.insert(p.end(), seg.begin() + 1, seg.end());
      }
      paths.push_back(std::move(p));
    }
    ConflictDetector d(robots, 10);
    const auto samples = pointers(paths);
    const auto brute = d.first_conflict_brute_force(samples);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_same(d.first_conflict(samples), brute);
    long pairs = 0;
    expect_same(d.first_conflict(samples, &pairs), brute);
    EXPECT_EQ(pairs, count_brute_force(robots, paths));
    with_conflict += brute ? 1 : 0;
  }
  // The generator must exercise both outcomes.
  EXPECT_GT(with_conflict, 20);
  EXPECT_LT(with_conflict, 150);
}

}  // namespace
}  // namespace mrmp
