// The generated scenarios of the CBS-MP paper (paper_scenarios.h): valid
// requests, the properties each experiment relies on, agreement with the
// hand-written examples, and a tiny instance of each solved by CBS-MP and
// passed by the independent validator.
#include "mrmp/bench/paper_scenarios.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/collision.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/core/team.h"
#include "mrmp/io/scenario_loader.h"
#include "test_util.h"

namespace mrmp {
namespace {

using test::example;
using test::expect_valid;

// Starts and goals valid (inside bounds and joint limits, clear of obstacles)
// and pairwise apart: what Team::check_request verifies, plus our own look at
// the bounds with the exact AABBs.
void expect_valid_request(const Scenario& sc) {
  const auto err = Team::check_request(sc);
  ASSERT_FALSE(err.has_value()) << err->code << ": " << err->message << " (" << err->agent << ")";
  auto world = std::make_shared<const CollisionWorld>(sc.workspace);
  std::vector<Transform> tf;
  for (const Agent& a : sc.agents) {
    auto robot = std::make_shared<const MountedRobot>(sc.robot_models.at(a.model), a.base);
    ValidityChecker checker(world, robot);
    EXPECT_EQ(checker.check(a.start), Validity::kValid) << a.id;
    EXPECT_EQ(checker.check(a.goal), Validity::kValid) << a.id;
    EXPECT_TRUE(sc.workspace.bounds.contains(robot_aabb(*robot, a.start, &tf))) << a.id;
    EXPECT_TRUE(sc.workspace.bounds.contains(robot_aabb(*robot, a.goal, &tf))) << a.id;
  }
}

// Same workspace, models' kinds and agents (ids, starts, goals, bases) to 1e-4.
void expect_same_problem(const Scenario& generated, const Scenario& file) {
  EXPECT_TRUE(generated.workspace.bounds.min.isApprox(file.workspace.bounds.min, 1e-9));
  EXPECT_TRUE(generated.workspace.bounds.max.isApprox(file.workspace.bounds.max, 1e-9));
  ASSERT_EQ(generated.workspace.obstacles.size(), file.workspace.obstacles.size());
  for (size_t i = 0; i < file.workspace.obstacles.size(); ++i) {
    const Shape& g = generated.workspace.obstacles[i];
    const Shape& f = file.workspace.obstacles[i];
    EXPECT_EQ(g.kind, f.kind);
    EXPECT_TRUE(g.pose.xyz.isApprox(f.pose.xyz, 1e-9));
    EXPECT_NEAR((g.pose.rpy - f.pose.rpy).norm(), 0.0, 1e-9);
    EXPECT_NEAR(g.radius, f.radius, 1e-9);
    EXPECT_NEAR((g.size - f.size).norm(), 0.0, 1e-9);
  }
  ASSERT_EQ(generated.agents.size(), file.agents.size());
  for (size_t i = 0; i < file.agents.size(); ++i) {
    const Agent& g = generated.agents[i];
    const Agent& f = file.agents[i];
    EXPECT_EQ(g.model, f.model);
    EXPECT_NEAR((g.start - f.start).norm(), 0.0, 1e-4) << f.id;
    EXPECT_NEAR((g.goal - f.goal).norm(), 0.0, 1e-4) << f.id;
    EXPECT_NEAR((g.base.xyz - f.base.xyz).norm(), 0.0, 1e-4) << f.id;
    // Base yaw compared as a rotation (pi and -pi are the same).
    EXPECT_NEAR(std::abs(wrap_angle(g.base.rpy.z() - f.base.rpy.z())), 0.0, 1e-4) << f.id;
    const RobotModel& gm = *generated.robot_models.at(g.model);
    const RobotModel& fm = *file.robot_models.at(f.model);
    EXPECT_EQ(gm.kind(), fm.kind());
    EXPECT_TRUE(gm.max_velocity().isApprox(fm.max_velocity(), 1e-9));
    EXPECT_EQ(gm.shapes().size(), fm.shapes().size());
    // Same robot: same world bounds at start and goal.
    auto gr = std::make_shared<const MountedRobot>(generated.robot_models.at(g.model), g.base);
    auto fr = std::make_shared<const MountedRobot>(file.robot_models.at(f.model), f.base);
    std::vector<Transform> tf;
    EXPECT_TRUE(robot_aabb(*gr, g.start, &tf).min.isApprox(robot_aabb(*fr, f.start, &tf).min, 1e-3))
        << f.id;
    EXPECT_TRUE(robot_aabb(*gr, g.goal, &tf).max.isApprox(robot_aabb(*fr, f.goal, &tf).max, 1e-3))
        << f.id;
  }
}

TEST(PaperScenarioI, ValidAtEverySize) {
  for (auto layout :
       {paper::CrossingLayout::kConstantDensity, paper::CrossingLayout::kConstantSpacing}) {
    for (int n : {2, 4, 8, 16, 32, 64}) {
      SCOPED_TRACE(std::string(paper::to_string(layout)) + " N=" + std::to_string(n));
      const Scenario sc = paper::crossing(n, layout);
      ASSERT_EQ(static_cast<int>(sc.agents.size()), n);
      expect_valid_request(sc);
      EXPECT_EQ(sc.planner.conflict_tree_limit, 64);
      EXPECT_FALSE(sc.planner.allow_wait);
      EXPECT_TRUE(sc.workspace.obstacles.empty());
      // Half go left to right, half bottom to top.
      int lr = 0, bt = 0;
      for (const Agent& a : sc.agents) {
        const Config d = a.goal - a.start;
        if (d.x() > 0 && std::abs(d.y()) < 1e-12) ++lr;
        if (d.y() > 0 && std::abs(d.x()) < 1e-12) ++bt;
      }
      EXPECT_EQ(lr, n / 2);
      EXPECT_EQ(bt, n / 2);
    }
  }
}

TEST(PaperScenarioI, DensityConstantAcrossTeamSizes) {
  for (int n : {2, 4, 8, 16, 32, 64}) {
    const Scenario sc = paper::crossing(n);
    const Vec3 extent = sc.workspace.bounds.max - sc.workspace.bounds.min;
    EXPECT_NEAR(n / (extent.x() * extent.y()), paper::kCrossingDensity, 1e-9) << n;
    EXPECT_NEAR(extent.x(), extent.y(), 1e-12);
  }
  // The spacing layout keeps the lanes 2 m apart instead (its area density falls).
  for (int n : {4, 8, 16, 64}) {
    const Scenario sc = paper::crossing(n, paper::CrossingLayout::kConstantSpacing);
    EXPECT_NEAR(sc.agents[1].start.y() - sc.agents[0].start.y(), 2.0, 1e-9) << n;
  }
}

TEST(PaperScenarioI, MatchesTheHandWrittenExamples) {
  // crossing-8.yaml is both layouts at N = 8; crossing-16.yaml is the spacing layout.
  const Scenario c8 = io::load_scenario(example("crossing-8.yaml"));
  expect_same_problem(paper::crossing(8), c8);
  expect_same_problem(paper::crossing(8, paper::CrossingLayout::kConstantSpacing), c8);
  expect_same_problem(paper::crossing(16, paper::CrossingLayout::kConstantSpacing),
                      io::load_scenario(example("crossing-16.yaml")));
  EXPECT_THROW(paper::crossing(3), std::invalid_argument);
  EXPECT_THROW(paper::crossing(0), std::invalid_argument);
}

TEST(PaperScenarioII, ValidAndEntangled) {
  for (int n : {2, 4, 6, 8}) {
    SCOPED_TRACE("N=" + std::to_string(n));
    const Scenario sc = paper::arms(n);
    ASSERT_EQ(static_cast<int>(sc.agents.size()), n);
    expect_valid_request(sc);
    EXPECT_EQ(sc.planner.conflict_tree_limit, 16);
    const Vec3 centre = 0.5 * (sc.workspace.bounds.min + sc.workspace.bounds.max);
    std::vector<std::shared_ptr<const MountedRobot>> robots;
    for (const Agent& a : sc.agents) {
      robots.push_back(std::make_shared<const MountedRobot>(sc.robot_models.at(a.model), a.base));
      // Every arm reaches the shared centre.
      EXPECT_LT((a.base.xyz - centre).head<2>().norm(), paper::kArmReach) << a.id;
    }
    // Entangled: every forearm tip is near the centre, inside every other
    // arm's reach, and each arm is nearly in contact with another (that
    // arm's shoulder turned by 0.1 rad touches it).
    std::vector<Transform> tf;
    for (size_t i = 0; i < robots.size(); ++i) {
      const Agent& a = sc.agents[i];
      const double yaw = a.base.rpy.z() + a.start[0];
      const Vec3 elbow = a.base.xyz + Vec3(std::cos(yaw), std::sin(yaw), 0);
      const Vec3 tip =
          elbow + 0.8 * Vec3(std::cos(yaw + a.start[1]), std::sin(yaw + a.start[1]), 0);
      EXPECT_LT((tip - centre).head<2>().norm(), 0.25) << a.id;
      for (const Agent& b : sc.agents) {
        EXPECT_LT((tip - b.base.xyz).head<2>().norm(), paper::kArmReach) << a.id << " " << b.id;
      }
      bool touches = false;
      for (size_t j = 0; j < robots.size(); ++j) {
        for (double d : {-0.1, 0.1}) {
          Config q = sc.agents[j].start;
          q[0] += d;
          touches = touches || (j != i && robots_collide(*robots[i], a.start, *robots[j], q));
        }
      }
      EXPECT_TRUE(touches) << a.id << " is not nearly in contact with another arm";
    }
    // They must coordinate: moving every arm straight from start to goal at
    // the same time makes some pair collide.
    bool collide = false;
    for (int k = 0; k <= 100 && !collide; ++k) {
      const double s = k / 100.0;
      for (size_t i = 0; i < robots.size() && !collide; ++i) {
        for (size_t j = i + 1; j < robots.size() && !collide; ++j) {
          const Config qi = sc.agents[i].start + s * (sc.agents[i].goal - sc.agents[i].start);
          const Config qj = sc.agents[j].start + s * (sc.agents[j].goal - sc.agents[j].start);
          collide = robots_collide(*robots[i], qi, *robots[j], qj);
        }
      }
    }
    EXPECT_TRUE(collide) << "independent straight motions should conflict";
  }
}

TEST(PaperScenarioII, FourArmsIsTheHandWrittenExample) {
  const Scenario file = io::load_scenario(example("four-arms.yaml"));
  expect_same_problem(paper::arms(4), file);
  EXPECT_THROW(paper::arms(1), std::invalid_argument);
  EXPECT_THROW(paper::arms(9), std::invalid_argument);
}

TEST(PaperScenarioIII, IsTheHandWrittenExample) {
  const Scenario sc = paper::heterogeneous();
  expect_valid_request(sc);
  expect_same_problem(sc, io::load_scenario(example("heterogeneous.yaml")));
}

// A tiny instance of each scenario, planned by CBS-MP and validated.
TEST(PaperScenarios, TinyInstancesSolveAndValidate) {
  for (int number : {1, 2, 3}) {
    SCOPED_TRACE("scenario " + std::to_string(number));
    Scenario sc = paper::scenario(number, 2);
    sc.planner.time_limit = 20;
    const Plan plan = plan_cbs_mp(sc);
    expect_valid(sc, plan);
    EXPECT_EQ(plan.agents.size(), sc.agents.size());
  }
}

// Scenario IV's use of the API: one Team, queried by CBS-MP without growth,
// keeps exactly the roadmap it was given.
TEST(PaperScenarios, FixedRoadmapQueryDoesNotGrow) {
  Scenario sc = paper::crossing(2);
  sc.planner.roadmap_samples = 100;
  sc.planner.time_limit = 20;
  Team team(sc);
  Termination stop(20, nullptr);
  (void)team.prepare(stop, 0);
  const auto before = team.roadmap_sizes();
  const Plan plan = query_cbs_mp(team, stop, false, nullptr);
  EXPECT_EQ(team.roadmap_sizes(), before);
  if (plan.status == Status::kSolved) expect_valid(sc, plan);
}

}  // namespace
}  // namespace mrmp
