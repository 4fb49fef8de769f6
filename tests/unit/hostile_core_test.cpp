// Hostile numbers reaching the planning core directly (issue 32): every one
// ends in a typed outcome (a PlanError naming its field, a Violation naming
// its field, or a valid plan) within its limits; nothing throws, aborts or
// runs unbounded.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "mrmp/core/angle.h"
#include "mrmp/core/collision.h"
#include "mrmp/core/input_checks.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/core/planner.h"
#include "mrmp/core/team.h"
#include "test_util.h"

namespace mrmp {
namespace {

using test::box;
using test::cfg;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::shared_ptr<const RobotModel> agv() {
  return std::make_shared<RobotModel>("agv", RobotKind::kPlanar,
                                      std::vector<Shape>{box(0.6, 0.4, 0.4, {0, 0, 0.2})},
                                      std::vector<Joint>{}, cfg({1.0, 1.0, 1.0}));
}

std::shared_ptr<const RobotModel> arm(Joint j) {
  j.link = {box(0.8, 0.1, 0.1, {0.4, 0, 0})};
  return std::make_shared<RobotModel>("arm", RobotKind::kSerialChain, std::vector<Shape>{},
                                      std::vector<Joint>{j}, cfg({1.0}));
}

Joint good_joint() {
  Joint j;
  j.name = "slew";
  j.origin.xyz = Vec3(0, 0, 0.5);
  j.axis = Vec3::UnitZ();
  j.lower = -3;
  j.upper = 3;
  return j;
}

// One AGV in an empty 10 x 10 x 2 m hall, from (1, 1) to (9, 9).
Scenario hall() {
  Scenario sc;
  sc.source = "hostile";
  sc.workspace.name = "hall";
  sc.workspace.bounds = Aabb{Vec3::Zero(), Vec3(10, 10, 2)};
  sc.robot_models["agv"] = agv();
  Agent a;
  a.id = "agv-1";
  a.model = "agv";
  a.start = cfg({1, 1, 0});
  a.goal = cfg({9, 9, 1});
  sc.agents.push_back(a);
  sc.planner.time_limit = 10;
  sc.planner.roadmap_samples = 100;
  sc.planner.growth_samples = 100;
  return sc;
}

Scenario arm_cell(Joint j) {
  Scenario sc = hall();
  sc.robot_models.clear();
  sc.robot_models["arm"] = arm(std::move(j));
  sc.agents[0].model = "arm";
  sc.agents[0].base.xyz = Vec3(5, 5, 0);
  sc.agents[0].start = cfg({0});
  sc.agents[0].goal = cfg({1});
  return sc;
}

void expect_refused(const Plan& p, Status status, const std::string& code,
                    const std::string& field) {
  ASSERT_EQ(p.status, status) << (p.error ? p.error->code + ": " + p.error->message : "");
  ASSERT_TRUE(p.error.has_value());
  EXPECT_EQ(p.error->code, code) << p.error->message;
  EXPECT_TRUE(contains(p.error->message, field)) << p.error->message;
}

// --- The one angle convention. ---

TEST(HostileCoreAngles, WrapAndShortestTurnAgreeUpToTheCap) {
  for (double a : {0.0, 1.0, -3.0, M_PI, -M_PI, 1e3 + 0.5, -7e5 - 0.25, kMaxAngle, -kMaxAngle}) {
    const double w = wrap_angle(a);
    EXPECT_GE(w, -M_PI);
    EXPECT_LT(w, M_PI);
    // The planner's wrapped yaw is the validator's: the turn between them is nil.
    EXPECT_LE(std::abs(shortest_turn(w - a)), 1e-9) << a;
  }
  EXPECT_TRUE(angle_in_range(kMaxAngle));
  EXPECT_FALSE(angle_in_range(1e300));
  EXPECT_FALSE(angle_in_range(kNaN));
  EXPECT_FALSE(angle_in_range(-kInf));
}

TEST(HostileCoreAngles, HugeStartYawIsRefusedNamingTheField) {
  Scenario sc = hall();
  sc.agents[0].start[2] = 1e300;
  expect_refused(plan_team(sc), Status::kInvalidRequest, "invalid_start", "agents[0].start[2]");
  sc.agents[0].start[2] = 0;
  sc.agents[0].goal[2] = -2e6;
  expect_refused(plan_team(sc), Status::kInvalidRequest, "invalid_goal", "agents[0].goal[2]");
}

TEST(HostileCoreAngles, LargeYawWithinTheCapPlansAValidPlan) {
  // Planner and validator agree on a yaw of 1e5 rad (before, 1e300 was
  // planned and the plan then failed validation).
  Scenario sc = hall();
  sc.agents[0].start[2] = 1e5 + 0.3;
  sc.agents[0].goal[2] = -1e5;
  const Plan p = plan_team(sc);
  test::expect_valid(sc, p);
}

TEST(HostileCoreAngles, ValidatorRefusesWaypointYawBeyondTheCap) {
  Scenario sc = hall();
  Plan p;
  p.status = Status::kSolved;
  p.time_step = 0.1;
  p.agents.push_back({"agv-1", {{0, cfg({1, 1, 1e300})}, {20, cfg({9, 9, 1})}}});
  const ValidationReport r = validate_plan(sc, p);
  ASSERT_TRUE(r.violation);
  EXPECT_EQ(r.violation->kind, "invalid_plan");
  EXPECT_TRUE(contains(r.violation->message, "agents[0].waypoints[0].q[2]"))
      << r.violation->message;
}

// --- The validator: typed results, bounded samples. ---

Plan straight_plan(double t_end) {
  Plan p;
  p.status = Status::kSolved;
  p.time_step = 0.1;
  p.agents.push_back({"agv-1", {{0, cfg({1, 1, 0})}, {t_end, cfg({9, 9, 1})}}});
  return p;
}

TEST(HostileCoreValidator, BadTimeStepsAreTypedViolations) {
  const Scenario sc = hall();
  for (double ts : {0.0, -0.1, kNaN, kInf}) {
    Plan p = straight_plan(20);
    p.time_step = ts;
    ValidationReport r;
    ASSERT_NO_THROW(r = validate_plan(sc, p)) << ts;
    ASSERT_TRUE(r.violation) << ts;
    EXPECT_EQ(r.violation->kind, "invalid_plan") << ts;
    EXPECT_TRUE(contains(r.violation->message, "time_step")) << r.violation->message;
  }
}

TEST(HostileCoreValidator, TinyTimeStepOrHugeHorizonIsRefusedByTheSampleCap) {
  const Scenario sc = hall();
  const std::string cap = std::to_string(kMaxValidationSamples);
  {
    Plan p = straight_plan(20);
    p.time_step = 1e-300;
    const auto t0 = std::chrono::steady_clock::now();
    const ValidationReport r = validate_plan(sc, p);
    EXPECT_LT(seconds_since(t0), 1.0);
    ASSERT_TRUE(r.violation);
    EXPECT_EQ(r.violation->kind, "too_many_samples");
    EXPECT_TRUE(contains(r.violation->message, cap)) << r.violation->message;
    EXPECT_EQ(r.samples, 0);
  }
  // A valid but very slow last segment: 1e9 s to cross the hall.
  {
    const Plan p = straight_plan(1e9);
    const auto t0 = std::chrono::steady_clock::now();
    const ValidationReport r = validate_plan(sc, p);
    EXPECT_LT(seconds_since(t0), 1.0);
    ASSERT_TRUE(r.violation);
    EXPECT_EQ(r.violation->kind, "too_many_samples");
    EXPECT_TRUE(contains(r.violation->message, "sample_dt")) << r.violation->message;
  }
  // The same through a tiny sample_dt.
  {
    ValidationOptions o;
    o.sample_dt = 1e-9;
    const ValidationReport r = validate_plan(sc, straight_plan(20), o);
    ASSERT_TRUE(r.violation);
    EXPECT_EQ(r.violation->kind, "too_many_samples");
  }
  // Within the cap: validated.
  EXPECT_FALSE(validate_plan(sc, straight_plan(20)).violation);
}

TEST(HostileCoreValidator, EarlierWaypointProblemStillWinsOverAHugeHorizon) {
  const Scenario sc = hall();
  Plan p = straight_plan(1e9);
  p.agents[0].waypoints.insert(p.agents[0].waypoints.begin() + 1, {0.1, cfg({5, 5, 0})});
  const ValidationReport r = validate_plan(sc, p);
  ASSERT_TRUE(r.violation);
  EXPECT_EQ(r.violation->kind, "velocity");
}

TEST(HostileCoreValidator, BadScenarioNumbersAreTypedViolations) {
  const Plan p = straight_plan(20);
  {
    Scenario sc = hall();
    sc.workspace.obstacles.push_back(box(1, 1, 1, {kNaN, 5, 0.5}));
    const ValidationReport r = validate_plan(sc, p);
    ASSERT_TRUE(r.violation);
    EXPECT_EQ(r.violation->kind, "invalid_scenario");
    EXPECT_TRUE(contains(r.violation->message, "workspace.obstacles[0].pose"))
        << r.violation->message;
  }
  {
    Scenario sc = hall();
    sc.agents.push_back(sc.agents[0]);
    const ValidationReport r = validate_plan(sc, p);
    ASSERT_TRUE(r.violation);
    EXPECT_EQ(r.violation->kind, "invalid_scenario");
    EXPECT_TRUE(contains(r.violation->message, "agents[1].id")) << r.violation->message;
  }
  {
    Scenario sc = hall();
    sc.agents[0].start = cfg({1, 1});
    const ValidationReport r = validate_plan(sc, p);
    ASSERT_TRUE(r.violation);
    EXPECT_EQ(r.violation->kind, "invalid_scenario");
  }
}

// --- Shapes, poses and forward kinematics: checked after every transform. ---

Shape overflowing_mesh() {
  auto mesh = std::make_shared<MeshData>();
  mesh->vertices = {Vec3(0, 0, 0), Vec3(1e200, 0, 0), Vec3(0, 1e200, 0), Vec3(0, 0, 1e200)};
  mesh->triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh = mesh;
  s.mesh_file = "huge.stl";
  s.scale = Vec3::Constant(1e200);  // each factor finite, the product not
  s.pose.xyz = Vec3(5, 5, 1);
  return s;
}

TEST(HostileCoreGeometry, ObstaclesOutOfRangeAreRefusedNamingTheField) {
  struct Case {
    Shape shape;
    std::string field;
  };
  Shape far = box(1, 1, 1, {1e300, 5, 0.5});
  Shape turned = box(1, 1, 1, {5, 5, 0.5}, {0, 0, 1e300});
  Shape huge = box(1e300, 1, 1, {5, 5, 0.5});
  Shape bad_index = overflowing_mesh();
  bad_index.scale = Vec3::Ones();
  auto m = std::make_shared<MeshData>(*bad_index.mesh);
  m->triangles.push_back({0, 1, 99});
  bad_index.mesh = m;
  for (const Case& c : {Case{far, "workspace.obstacles[0].pose.xyz"},
                        Case{turned, "workspace.obstacles[0].pose.rpy[2]"},
                        Case{huge, "workspace.obstacles[0].size[0]"},
                        Case{overflowing_mesh(), "workspace.obstacles[0] (mesh 'huge.stl')"},
                        Case{bad_index, "names vertex 99"}}) {
    Scenario sc = hall();
    sc.workspace.obstacles.push_back(c.shape);
    expect_refused(plan_team(sc), Status::kInvalidRequest, "invalid_workspace", c.field);
  }
  Scenario sc = hall();
  sc.workspace.bounds.max.x() = 1e300;
  expect_refused(plan_team(sc), Status::kInvalidRequest, "invalid_workspace", "workspace.bounds");
}

TEST(HostileCoreGeometry, RobotModelsOutOfRangeAreRefusedNamingTheField) {
  {
    Joint j = good_joint();
    j.axis = Vec3::Zero();  // forward kinematics would be NaN
    expect_refused(plan_team(arm_cell(j)), Status::kInvalidRequest, "invalid_model",
                   "robot_models.arm.joints[0] (slew).axis");
  }
  {
    Joint j = good_joint();
    j.lower = 1;
    j.upper = -1;
    expect_refused(plan_team(arm_cell(j)), Status::kInvalidRequest, "invalid_model",
                   "robot_models.arm.joints[0] (slew).limits");
  }
  {
    Joint j = good_joint();
    j.lower = -1e300;
    j.upper = 1e300;
    expect_refused(plan_team(arm_cell(j)), Status::kInvalidRequest, "invalid_model",
                   "(slew).limits");
  }
  {
    Joint j = good_joint();
    j.origin.xyz = Vec3(0, 0, kInf);
    expect_refused(plan_team(arm_cell(j)), Status::kInvalidRequest, "invalid_model",
                   "(slew).origin.xyz");
  }
  {
    Scenario sc = hall();
    sc.robot_models["agv"] = std::make_shared<RobotModel>(
        "agv", RobotKind::kPlanar, std::vector<Shape>{overflowing_mesh()}, std::vector<Joint>{},
        cfg({1.0, 1.0, 1.0}));
    expect_refused(plan_team(sc), Status::kInvalidRequest, "invalid_model",
                   "robot_models.agv.geometry[0]");
  }
  {
    Scenario sc = arm_cell(good_joint());
    sc.agents[0].base.rpy.z() = 1e300;
    expect_refused(plan_team(sc), Status::kInvalidRequest, "invalid_option",
                   "agents[0].base.rpy[2]");
  }
  {
    Scenario sc = hall();
    sc.robot_models["agv"] = nullptr;
    expect_refused(plan_team(sc), Status::kInvalidRequest, "unknown_model", "agv");
  }
}

TEST(HostileCoreGeometry, EveryAlgorithmRefusesTheSameWay) {
  for (Algorithm alg : {Algorithm::kCbsMp, Algorithm::kDecoupledPrm, Algorithm::kCompositePrm}) {
    Scenario sc = hall();
    sc.planner.algorithm = alg;
    sc.agents[0].start[2] = 1e300;
    expect_refused(plan_team(sc), Status::kInvalidRequest, "invalid_start", "agents[0].start[2]");
  }
}

// --- Sample counts derived from the input. ---

TEST(HostileCoreSamples, NanometreObstacleGetsTheResolutionFloor) {
  Scenario sc = hall();
  sc.workspace.obstacles.push_back(box(1e-9, 1e-9, 1e-9, {5, 2, 0.5}));
  const CollisionWorld world(sc.workspace);
  const double r = default_motion_resolution(*sc.robot_models["agv"], world);
  const double diagonal = (sc.workspace.bounds.max - sc.workspace.bounds.min).norm();
  EXPECT_GE(r, diagonal * kMinResolutionFraction);
  EXPECT_LE(r, 0.05);
  // Planning ends (solved, or timeout) in its time limit; no bad_alloc, no minutes.
  sc.planner.time_limit = 3;
  const auto t0 = std::chrono::steady_clock::now();
  const Plan p = plan_team(sc);
  EXPECT_LT(seconds_since(t0), sc.planner.time_limit + 1.0);
  EXPECT_TRUE(p.status == Status::kSolved || p.status == Status::kTimeout)
      << to_string(p.status) << (p.error ? ": " + p.error->message : "");
  if (p.status == Status::kSolved) test::expect_valid(sc, p);
}

TEST(HostileCoreSamples, ResolutionUnchangedForOrdinaryFeatures) {
  Scenario sc = hall();
  sc.workspace.obstacles.push_back(box(0.1, 1, 1, {5, 2, 0.5}));
  const CollisionWorld world(sc.workspace);
  EXPECT_DOUBLE_EQ(default_motion_resolution(*sc.robot_models["agv"], world), 0.025);
}

TEST(HostileCoreSamples, MotionNeedingTooManyChecksIsRefusedUnchecked) {
  Scenario sc = hall();
  auto world = std::make_shared<const CollisionWorld>(sc.workspace);
  auto robot = std::make_shared<const MountedRobot>(sc.robot_models["agv"], Pose{});
  auto checker = std::make_shared<const ValidityChecker>(world, robot);
  // A resolution so fine that one segment across the hall needs > kMaxMotionChecks.
  const MotionValidator motion(checker, 1e-9);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(motion.check_motion(cfg({1, 1, 0}), cfg({9, 9, 0})));
  EXPECT_FALSE(motion.check_motion(cfg({1, 1, 0}), cfg({1, 1, 0}), kMaxMotionChecks));
  EXPECT_LT(seconds_since(t0), 0.5);
}

TEST(HostileCoreSamples, PlanHorizonCapNamesTheTimeStep) {
  // A robot at 1 mm/s crossing the hall at a 1 ms step: ~11 million steps.
  Scenario sc = hall();
  sc.robot_models["agv"] = std::make_shared<RobotModel>(
      "agv", RobotKind::kPlanar, std::vector<Shape>{box(0.6, 0.4, 0.4, {0, 0, 0.2})},
      std::vector<Joint>{}, cfg({1e-3, 1e-3, 1e-3}));
  sc.planner.time_step = 1e-3;
  expect_refused(plan_team(sc), Status::kInvalidRequest, "invalid_option", "planner.time_step");
  const Plan p = plan_team(sc);
  EXPECT_TRUE(contains(p.error->message, std::to_string(kMaxPlanSteps))) << p.error->message;
}

TEST(HostileCoreSamples, NonFiniteTimeLimitIsRefusedNotConverted) {
  Scenario sc = hall();
  for (double t : {kNaN, -kInf, kInf, -1.0}) {
    sc.planner.time_limit = t;
    const Plan p = plan_team(sc);
    ASSERT_EQ(p.status, Status::kInvalidRequest) << t;
    EXPECT_TRUE(p.error->code == "invalid_time_limit" || p.error->code == "time_limit_exceeded")
        << p.error->code;
  }
}

// --- The deadline covers the preparation. ---

// `n` small boxes in a 1 km hall, far from the robot's lane (1, 1) -> (9, 1).
Scenario big_hall(int n) {
  Scenario sc = hall();
  sc.workspace.bounds = Aabb{Vec3::Zero(), Vec3(1000, 1000, 2)};
  sc.agents[0].start = cfg({1, 1, 0});
  sc.agents[0].goal = cfg({9, 1, 0});
  sc.workspace.obstacles.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double x = 20.0 + (i % 600) * 1.6;
    const double y = 20.0 + (i / 600) * 1.9 * (200000.0 / n);
    sc.workspace.obstacles.push_back(box(0.5, 0.5, 1, {x, y, 0.5}));
  }
  return sc;
}

void expect_within_deadline(const Scenario& sc) {
  const double margin = 1.0;
  const auto t0 = std::chrono::steady_clock::now();
  const Plan p = plan_team(sc);
  const double wall = seconds_since(t0);
  EXPECT_LT(wall, sc.planner.time_limit + margin);
  ASSERT_TRUE(p.status == Status::kTimeout || p.status == Status::kSolved)
      << to_string(p.status) << (p.error ? ": " + p.error->message : "");
  if (p.status == Status::kTimeout) {
    ASSERT_TRUE(p.error);
    EXPECT_EQ(p.error->code, "timeout");
  }
}

TEST(HostileCoreDeadline, BigObstacleSetEndsWithinTheTimeLimit) {
  // 200 000 boxes: making their FCL objects and the broadphase took seconds
  // (each twice: the request checks built a world of their own) before the
  // deadline was even set.
  Scenario sc = big_hall(200000);
  sc.planner.time_limit = 0.3;
  expect_within_deadline(sc);
}

TEST(HostileCoreDeadline, BroadphaseBuildThatWouldOverrunIsNotStarted) {
  // Fewer boxes, a longer limit: the objects are made in time, and the
  // uninterruptible bulk build either fits or is not begun.
  for (double limit : {0.5, 1.0}) {
    Scenario sc = big_hall(60000);
    sc.planner.time_limit = limit;
    expect_within_deadline(sc);
  }
}

TEST(HostileCoreDeadline, CancelledBeforeStartEndsAtOnce) {
  Scenario sc = hall();
  for (int i = 0; i < 20000; ++i)
    sc.workspace.obstacles.push_back(box(0.01, 0.01, 0.01, {5 + 1e-4 * i, 5, 1.5}));
  std::atomic<bool> cancel{true};
  const Plan p = plan_team(sc, &cancel);
  ASSERT_EQ(p.status, Status::kCancelled)
      << to_string(p.status) << (p.error ? ": " + p.error->message : "");
  EXPECT_EQ(p.error->code, "cancelled");
}

}  // namespace
}  // namespace mrmp
