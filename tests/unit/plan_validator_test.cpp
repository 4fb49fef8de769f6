#include "mrmp/core/plan_validator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "test_util.h"

namespace mrmp {
namespace {

Config cfg(std::initializer_list<double> values) {
  Config q(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double v : values) q[i++] = v;
  return q;
}

Waypoint wp(double t, std::initializer_list<double> q) {
  return Waypoint{t, cfg(q)};
}

Shape box_shape(const Vec3& size, const Vec3& xyz = Vec3::Zero()) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = size;
  s.pose.xyz = xyz;
  return s;
}

Shape sphere_shape(double radius) {
  Shape s;
  s.kind = ShapeKind::kSphere;
  s.radius = radius;
  return s;
}

// A closed unit cube as a triangle mesh, centred on its origin.
Shape cube_mesh(const Vec3& scale, const Vec3& xyz) {
  auto mesh = std::make_shared<MeshData>();
  for (int i = 0; i < 8; ++i) {
    mesh->vertices.emplace_back((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
  }
  mesh->triangles = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                     {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh = mesh;
  s.mesh_file = "cube.stl";
  s.scale = scale;
  s.pose.xyz = xyz;
  return s;
}

std::shared_ptr<const RobotModel> shuttle_model() {
  return std::make_shared<RobotModel>("shuttle", RobotKind::kHolonomic2d,
                                      std::vector<Shape>{box_shape({0.5, 0.5, 0.5}, {0, 0, 0.25})},
                                      std::vector<Joint>{}, cfg({1.0, 1.0}));
}

std::shared_ptr<const RobotModel> agv_model() {
  return std::make_shared<RobotModel>("agv", RobotKind::kPlanar,
                                      std::vector<Shape>{box_shape({0.8, 0.6, 0.5}, {0, 0, 0.25})},
                                      std::vector<Joint>{}, cfg({1.0, 1.0, 1.0}));
}

std::shared_ptr<const RobotModel> drone_model() {
  return std::make_shared<RobotModel>("drone", RobotKind::kFreeFlyer,
                                      std::vector<Shape>{sphere_shape(0.3)}, std::vector<Joint>{},
                                      cfg({2.0, 2.0, 1.0, 3.0}));
}

// Two revolute joints about z, links 1.0 m and 0.6 m long, 0.1 m thick, at z = 0.5.
std::shared_ptr<const RobotModel> arm_model() {
  Joint shoulder;
  shoulder.name = "shoulder";
  shoulder.origin.xyz = Vec3(0, 0, 0.5);
  shoulder.axis = Vec3::UnitZ();
  shoulder.lower = -1.5;
  shoulder.upper = 1.5;
  shoulder.link = {box_shape({1.0, 0.1, 0.1}, {0.5, 0, 0})};
  Joint elbow;
  elbow.name = "elbow";
  elbow.origin.xyz = Vec3(1.0, 0, 0);
  elbow.axis = Vec3::UnitZ();
  elbow.lower = -1.0;
  elbow.upper = 1.0;
  elbow.link = {box_shape({0.6, 0.1, 0.1}, {0.3, 0, 0})};
  return std::make_shared<RobotModel>("arm", RobotKind::kSerialChain, std::vector<Shape>{},
                                      std::vector<Joint>{shoulder, elbow}, cfg({1.0, 1.0}));
}

Agent make_agent(const std::string& id, const std::string& model, Config start, Config goal,
                 const Vec3& base = Vec3::Zero()) {
  Agent a;
  a.id = id;
  a.model = model;
  a.base.xyz = base;
  a.start = std::move(start);
  a.goal = std::move(goal);
  return a;
}

Scenario empty_scenario(const Vec3& max) {
  Scenario s;
  s.source = "test";
  s.workspace.name = "test";
  s.workspace.bounds = Aabb{Vec3::Zero(), max};
  return s;
}

Plan solved_plan() {
  Plan p;
  p.status = Status::kSolved;
  p.time_step = 0.1;
  return p;
}

AgentPath path(const std::string& id, std::vector<Waypoint> waypoints) {
  return AgentPath{id, std::move(waypoints)};
}

// The reported violation, or one of kind "none" so that every field check fails.
Violation first(const ValidationReport& report) {
  if (report.violation) return *report.violation;
  Violation none;
  none.kind = "none";
  none.t = std::numeric_limits<double>::quiet_NaN();
  return none;
}

void expect_message_names(const Violation& v) {
  EXPECT_NE(v.message.find(v.kind), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("'" + v.agent + "'"), std::string::npos) << v.message;
  if (!v.other.empty()) {
    EXPECT_NE(v.message.find("'" + v.other + "'"), std::string::npos) << v.message;
  }
  EXPECT_EQ(v.message.find('\n'), std::string::npos) << v.message;
}

// --- Two box robots on parallel lanes (y = 2 and y = 4) in a 10 x 10 m hall,
// one obstacle block north of the lanes at (5, 7). ---
class PlanValidatorBoxTeam : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario = empty_scenario({10, 10, 2});
    scenario.workspace.obstacles.push_back(box_shape({1, 1, 1}, {5, 7, 0.5}));
    scenario.robot_models["shuttle"] = shuttle_model();
    scenario.agents.push_back(make_agent("a", "shuttle", cfg({1, 2}), cfg({9, 2})));
    scenario.agents.push_back(make_agent("b", "shuttle", cfg({1, 4}), cfg({9, 4})));
    plan = solved_plan();
    // Exactly at max_velocity: the bound itself is allowed.
    plan.agents.push_back(path("a", {wp(0, {1, 2}), wp(8, {9, 2})}));
    plan.agents.push_back(path("b", {wp(0, {1, 4}), wp(8, {9, 4})}));
  }
  ValidationReport run(const ValidationOptions& o = {}) { return validate_plan(scenario, plan, o); }
  std::vector<Waypoint>& a() { return plan.agents[0].waypoints; }
  std::vector<Waypoint>& b() { return plan.agents[1].waypoints; }

  Scenario scenario;
  Plan plan;
};

TEST_F(PlanValidatorBoxTeam, ValidPlanPasses) {
  const ValidationReport r = run();
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
  // t = 0, 0.01, ..., 8.00 at the default tenth of the time step.
  EXPECT_EQ(r.samples, 801);
  EXPECT_EQ(r.pair_checks, 801);
}

TEST_F(PlanValidatorBoxTeam, SampleStepOption) {
  ValidationOptions o;
  o.sample_dt = 0.5;
  const ValidationReport r = run(o);
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
  EXPECT_EQ(r.samples, 17);
}

TEST_F(PlanValidatorBoxTeam, NotSolved) {
  plan.status = Status::kInfeasible;
  plan.error = PlanError{"infeasible", "no path for b", "b"};
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "not_solved");
  EXPECT_NE(v.message.find("infeasible"), std::string::npos) << v.message;
}

TEST_F(PlanValidatorBoxTeam, MissingAgent) {
  plan.agents.pop_back();
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "missing_agent");
  EXPECT_EQ(v.agent, "b");
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, UnknownAgent) {
  plan.agents.push_back(path("ghost", {wp(0, {1, 6})}));
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "unknown_agent");
  EXPECT_EQ(v.agent, "ghost");
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, DuplicatePathIsUnknown) {
  plan.agents.push_back(plan.agents[0]);
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "unknown_agent");
  EXPECT_EQ(v.agent, "a");
}

TEST_F(PlanValidatorBoxTeam, WrongDimension) {
  b()[1].q = cfg({9, 4, 0});
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "wrong_dimension");
  EXPECT_EQ(v.agent, "b");
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, NanInConfiguration) {
  a()[1].q[1] = std::numeric_limits<double>::quiet_NaN();
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "non_finite");
  EXPECT_EQ(v.agent, "a");
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, InfiniteTime) {
  b()[1].t = std::numeric_limits<double>::infinity();
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "non_finite");
  EXPECT_EQ(v.agent, "b");
}

TEST_F(PlanValidatorBoxTeam, EmptyPath) {
  b().clear();
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "empty_path");
  EXPECT_EQ(v.agent, "b");
}

TEST_F(PlanValidatorBoxTeam, FirstTimeNotZero) {
  for (Waypoint& w : a()) w.t += 0.5;
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "start_time");
  EXPECT_EQ(v.agent, "a");
  EXPECT_EQ(v.t, 0.0);
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, StartTimeRanksBeforeStartMismatch) {
  for (Waypoint& w : a()) w.t += 0.5;
  a()[0].q = cfg({1.2, 2});
  EXPECT_EQ(first(run()).kind, "start_time");
}

TEST_F(PlanValidatorBoxTeam, StartMismatch) {
  a()[0].q = cfg({1.2, 2});
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "start_mismatch");
  EXPECT_EQ(v.agent, "a");
  EXPECT_EQ(v.t, 0.0);
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, StartWithinToleranceMatches) {
  a()[0].q = cfg({1 + 1e-9, 2});
  const ValidationReport r = run();
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
}

TEST_F(PlanValidatorBoxTeam, GoalMismatch) {
  b()[1].q = cfg({8.5, 4});
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "goal_mismatch");
  EXPECT_EQ(v.agent, "b");
  EXPECT_DOUBLE_EQ(v.t, 8.0);
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, DecreasingTime) {
  a() = {wp(0, {1, 2}), wp(4, {5, 2}), wp(3.5, {5, 2}), wp(8, {9, 2})};
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "time_decreasing");
  EXPECT_EQ(v.agent, "a");
  EXPECT_DOUBLE_EQ(v.t, 4.0);
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, TooFast) {
  // 6 m in 2 s on the second segment, three times max_velocity.
  a() = {wp(0, {1, 2}), wp(2, {3, 2}), wp(4, {9, 2}), wp(8, {9, 2})};
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "velocity");
  EXPECT_EQ(v.agent, "a");
  EXPECT_DOUBLE_EQ(v.t, 2.0);
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, SlightlyTooFastIsCaught) {
  a() = {wp(0, {1, 2}), wp(7.99, {9, 2})};
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "velocity");
  EXPECT_EQ(v.agent, "a");
}

TEST_F(PlanValidatorBoxTeam, JumpInZeroTime) {
  a() = {wp(0, {1, 2}), wp(4, {5, 2}), wp(4, {5.5, 2}), wp(8, {9, 2})};
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "velocity");
  EXPECT_EQ(v.agent, "a");
  EXPECT_DOUBLE_EQ(v.t, 4.0);
}

TEST_F(PlanValidatorBoxTeam, RepeatedWaypointPasses) {
  a() = {wp(0, {1, 2}), wp(4, {5, 2}), wp(4, {5, 2}), wp(8, {9, 2})};
  const ValidationReport r = run();
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
}

TEST_F(PlanValidatorBoxTeam, OutOfBounds) {
  // Dips to y = 0.1; the 0.5 m box leaves the hall once y < 0.25, at t = 3.684.
  a() = {wp(0, {1, 2}), wp(4, {5, 0.1}), wp(8, {9, 2})};
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "bounds");
  EXPECT_EQ(v.agent, "a");
  EXPECT_GT(v.t, 3.684);
  EXPECT_LE(v.t, 3.70);
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, ThroughObstacle) {
  // Heads for (5, 8) across the block at (5, 7); contact from t = 3.25.
  b() = {wp(0, {1, 4}), wp(4, {5, 8}), wp(8, {9, 4})};
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "obstacle");
  EXPECT_EQ(v.agent, "b");
  EXPECT_GE(v.t, 3.25 - 1e-9);
  EXPECT_LE(v.t, 3.27);
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, EdgeClippingObstacleBetweenWaypointsIsCaught) {
  // Both waypoints of the middle edge, (3.5, 7) and (6.5, 7), are clear of the
  // block; the edge runs through it, first touching at t = 3.75.
  b() = {wp(0, {1, 4}), wp(3, {3.5, 7}), wp(6, {6.5, 7}), wp(9, {9, 4})};
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "obstacle");
  EXPECT_EQ(v.agent, "b");
  EXPECT_GE(v.t, 3.75 - 1e-9);
  EXPECT_LE(v.t, 3.77);

  // Sampling only at the waypoints misses it, which is why the validator sub-samples.
  ValidationOptions coarse;
  coarse.sample_dt = 3.0;
  const ValidationReport r = run(coarse);
  EXPECT_EQ(r.samples, 4);
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
}

TEST_F(PlanValidatorBoxTeam, RobotsCrossingAtTheSameTime) {
  // b cuts down through a's lane, level with a; they touch once b's y < 2.5.
  b() = {wp(0, {1, 4}), wp(4, {5, 0.5}), wp(8, {9, 4})};
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "robot_collision");
  EXPECT_EQ(v.agent, "a");
  EXPECT_EQ(v.other, "b");
  EXPECT_GE(v.t, 1.714);
  EXPECT_LE(v.t, 1.73);
  expect_message_names(v);
}

TEST_F(PlanValidatorBoxTeam, SamePlaceAtDifferentTimesPasses) {
  // b waits, then crosses a's lane at x = 1 long after a has left it.
  b() = {wp(0, {1, 4}), wp(2, {1, 4}), wp(6, {1, 0.6}), wp(14, {9, 4})};
  const ValidationReport r = run();
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
  EXPECT_EQ(r.samples, 1401);
}

TEST_F(PlanValidatorBoxTeam, AgentStaysAtGoalAfterArrival) {
  // a arrives at (9, 2) at t = 8; b later dips towards it and touches at t = 9.667.
  b() = {wp(0, {1, 4}), wp(8, {9, 4}), wp(10, {9, 2.2}), wp(12, {9, 4})};
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "robot_collision");
  EXPECT_EQ(v.agent, "a");
  EXPECT_EQ(v.other, "b");
  EXPECT_GT(v.t, 9.666);
  EXPECT_LE(v.t, 9.68);
}

TEST_F(PlanValidatorBoxTeam, EarliestViolationWins) {
  // a speeds at t = 4, b hits the block at t = 3.25: the block comes first.
  a() = {wp(0, {1, 2}), wp(4, {5, 2}), wp(5, {9, 2})};
  b() = {wp(0, {1, 4}), wp(4, {5, 8}), wp(8, {9, 4})};
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "obstacle");
  EXPECT_EQ(v.agent, "b");
}

TEST_F(PlanValidatorBoxTeam, WaypointViolationStopsSamplingAtItsTime) {
  // The velocity problem at t = 1 comes before b's collision at t = 1.7.
  a() = {wp(0, {1, 2}), wp(1, {2, 2}), wp(1.5, {4, 2}), wp(6.5, {9, 2})};
  b() = {wp(0, {1, 4}), wp(4, {5, 0.5}), wp(8, {9, 4})};
  const ValidationReport r = run();
  EXPECT_EQ(first(r).kind, "velocity");
  EXPECT_EQ(first(r).agent, "a");
  EXPECT_DOUBLE_EQ(first(r).t, 1.0);
  EXPECT_EQ(r.samples, 100);
}

TEST_F(PlanValidatorBoxTeam, RejectsBadInputsAsViolations) {
  // Unusable input is a typed violation naming its field, never an exception.
  ValidationOptions o;
  o.sample_dt = -1;
  EXPECT_EQ(first(run(o)).kind, "invalid_options");
  EXPECT_NE(first(run(o)).message.find("sample_dt"), std::string::npos);
  o = {};
  o.tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(first(run(o)).kind, "invalid_options");
  EXPECT_NE(first(run(o)).message.find("tolerance"), std::string::npos);
  plan.time_step = 0;
  EXPECT_EQ(first(run()).kind, "invalid_plan");
  EXPECT_NE(first(run()).message.find("time_step"), std::string::npos);
  plan.time_step = 0.1;
  scenario.agents[1].model = "nope";
  EXPECT_EQ(first(run()).kind, "invalid_scenario");
  EXPECT_NE(first(run()).message.find("agents[1].model"), std::string::npos);
}

// --- A planar AGV turning on the spot next to the x = 0 wall. Its 0.8 x 0.6
// footprint fits at x = 0.45 for yaw near 0 or pi, not near pi/4. ---
class PlanValidatorPlanar : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario = empty_scenario({10, 10, 2});
    scenario.robot_models["agv"] = agv_model();
    scenario.agents.push_back(
        make_agent("agv-1", "agv", cfg({0.45, 5, 3.0}), cfg({0.45, 5, -3.0})));
    plan = solved_plan();
  }
  ValidationReport run() { return validate_plan(scenario, plan); }

  Scenario scenario;
  Plan plan;
};

TEST_F(PlanValidatorPlanar, ShortTurnAcrossPiPasses) {
  // 3.0 -> -3.0 is a 0.28 rad turn through pi, within 1 rad/s. Taken the long
  // way it would be 6 rad/s, and sweep the footprint through the wall.
  plan.agents.push_back(path("agv-1", {wp(0, {0.45, 5, 3.0}), wp(1, {0.45, 5, -3.0})}));
  const ValidationReport r = run();
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
  EXPECT_EQ(r.samples, 101);
}

TEST_F(PlanValidatorPlanar, ShortTurnTooFast) {
  plan.agents.push_back(path("agv-1", {wp(0, {0.45, 5, 3.0}), wp(0.2, {0.45, 5, -3.0})}));
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "velocity");
  EXPECT_EQ(v.agent, "agv-1");
  EXPECT_DOUBLE_EQ(v.t, 0.0);
}

TEST_F(PlanValidatorPlanar, LongWayRoundHitsTheWall) {
  plan.agents.push_back(
      path("agv-1", {wp(0, {0.45, 5, 3.0}), wp(4, {0.45, 5, 0.0}), wp(8, {0.45, 5, -3.0})}));
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "bounds");
  EXPECT_EQ(v.agent, "agv-1");
  EXPECT_GT(v.t, 0.0);
  EXPECT_LT(v.t, 0.2);
}

TEST_F(PlanValidatorPlanar, YawComparedModuloTwoPi) {
  plan.agents.push_back(
      path("agv-1", {wp(0, {0.45, 5, 3.0 - 2 * M_PI}), wp(1, {0.45, 5, -3.0 + 2 * M_PI})}));
  const ValidationReport r = run();
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
}

TEST_F(PlanValidatorPlanar, WrongFinalYaw) {
  scenario.agents[0].start = cfg({5, 5, 3.0});
  scenario.agents[0].goal = cfg({5, 5, -3.0});
  plan.agents.push_back(path("agv-1", {wp(0, {5, 5, 3.0}), wp(1, {5, 5, -2.5})}));
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "goal_mismatch");
  EXPECT_EQ(v.agent, "agv-1");
  EXPECT_DOUBLE_EQ(v.t, 1.0);
}

// --- A spherical drone and a floor-to-ceiling pillar at (5, 5). ---
class PlanValidatorFreeFlyer : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario = empty_scenario({10, 10, 2});
    scenario.workspace.obstacles.push_back(test::cylinder(0.3, 2.0, {5, 5, 1}));
    scenario.robot_models["drone"] = drone_model();
    scenario.agents.push_back(make_agent("d", "drone", cfg({2, 5, 1, 0}), cfg({8, 5, 1, 0})));
    plan = solved_plan();
  }
  ValidationReport run() { return validate_plan(scenario, plan); }

  Scenario scenario;
  Plan plan;
};

TEST_F(PlanValidatorFreeFlyer, FlightAroundPillarPasses) {
  plan.agents.push_back(path("d", {wp(0, {2, 5, 1, 0}), wp(2, {4, 3.5, 1, 3.1}),
                                   wp(4, {6, 3.5, 1, -3.1}), wp(6, {8, 5, 1, 0})}));
  const ValidationReport r = run();
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
}

TEST_F(PlanValidatorFreeFlyer, StraightThroughPillar) {
  // Sphere (r 0.3) meets pillar (r 0.3) once x >= 4.4, at t = 2.4.
  plan.agents.push_back(path("d", {wp(0, {2, 5, 1, 0}), wp(6, {8, 5, 1, 0})}));
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "obstacle");
  EXPECT_EQ(v.agent, "d");
  EXPECT_GE(v.t, 2.4 - 1e-9);
  EXPECT_LE(v.t, 2.42);
}

TEST_F(PlanValidatorFreeFlyer, StraightThroughMeshBlock) {
  // A 1 x 1 x 2 m mesh block instead of the pillar; contact once x >= 4.2.
  scenario.workspace.obstacles = {cube_mesh({1, 1, 2}, {5, 5, 1})};
  plan.agents.push_back(path("d", {wp(0, {2, 5, 1, 0}), wp(6, {8, 5, 1, 0})}));
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "obstacle");
  EXPECT_EQ(v.agent, "d");
  EXPECT_GE(v.t, 2.2 - 1e-9);
  EXPECT_LE(v.t, 2.22);
}

TEST_F(PlanValidatorFreeFlyer, ClimbsThroughTheCeiling) {
  // Up to z = 1.9 under a 2 m ceiling: the top of the sphere leaves once z > 1.7.
  scenario.agents[0].goal = scenario.agents[0].start;
  plan.agents.push_back(
      path("d", {wp(0, {2, 5, 1, 0}), wp(1, {2, 5, 1.9, 0}), wp(2, {2, 5, 1, 0})}));
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "bounds");
  EXPECT_EQ(v.agent, "d");
  EXPECT_GT(v.t, 0.777);
  EXPECT_LE(v.t, 0.79);
}

// --- A two-joint arm mounted at (5, 5, 0). ---
class PlanValidatorArm : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario = empty_scenario({10, 10, 2});
    scenario.robot_models["arm"] = arm_model();
    scenario.robot_models["drone"] = drone_model();
    scenario.agents.push_back(make_agent("arm", "arm", cfg({0, 0}), cfg({1, 0.5}), {5, 5, 0}));
    plan = solved_plan();
  }
  ValidationReport run() { return validate_plan(scenario, plan); }

  Scenario scenario;
  Plan plan;
};

TEST_F(PlanValidatorArm, SwingPasses) {
  plan.agents.push_back(path("arm", {wp(0, {0, 0}), wp(1, {1, 0.5})}));
  const ValidationReport r = run();
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
}

TEST_F(PlanValidatorArm, JointLimit) {
  // The elbow (limit 1.0) goes from 0.5 to 1.4 over t = 1..2, crossing at t = 1.556.
  plan.agents.push_back(
      path("arm", {wp(0, {0, 0}), wp(1, {1, 0.5}), wp(2, {1, 1.4}), wp(3, {1, 0.5})}));
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "joint_limit");
  EXPECT_EQ(v.agent, "arm");
  EXPECT_NEAR(v.t, 1.0 + 0.5 / 0.9, 1e-9);
  EXPECT_NE(v.message.find("elbow"), std::string::npos) << v.message;
  expect_message_names(v);
}

TEST_F(PlanValidatorArm, ArmSweepsIntoHoveringDrone) {
  // The drone hovers 1.3 m out at bearing 0.5 rad; the straightened arm
  // (half-width 0.05) reaches it once the shoulder passes 0.2275 rad.
  const double bearing = 0.5;
  const Config hover = cfg({5 + 1.3 * std::cos(bearing), 5 + 1.3 * std::sin(bearing), 0.5, 0});
  scenario.agents[0].goal = cfg({1, 0});
  scenario.agents.push_back(make_agent("drone", "drone", hover, hover));
  plan.agents.push_back(path("arm", {wp(0, {0, 0}), wp(1, {1, 0})}));
  plan.agents.push_back(AgentPath{"drone", {Waypoint{0, hover}}});
  const Violation v = first(run());
  EXPECT_EQ(v.kind, "robot_collision");
  EXPECT_EQ(v.agent, "arm");
  EXPECT_EQ(v.other, "drone");
  EXPECT_GE(v.t, 0.22);
  EXPECT_LE(v.t, 0.24);
}

// --- All four kinds in one hall, none in another's way. ---
TEST(PlanValidatorMixed, HeterogeneousTeamPasses) {
  Scenario s = empty_scenario({10, 10, 2});
  s.robot_models["shuttle"] = shuttle_model();
  s.robot_models["agv"] = agv_model();
  s.robot_models["drone"] = drone_model();
  s.robot_models["arm"] = arm_model();
  s.agents.push_back(make_agent("box", "shuttle", cfg({1, 2}), cfg({9, 2})));
  s.agents.push_back(make_agent("agv", "agv", cfg({2, 8, 3.0}), cfg({2, 8, -3.0})));
  s.agents.push_back(make_agent("drone", "drone", cfg({8, 8, 1, 0}), cfg({8, 6, 1.5, 0})));
  s.agents.push_back(make_agent("arm", "arm", cfg({0, 0}), cfg({1, 0.5}), {5, 5, 0}));
  Plan p = solved_plan();
  p.agents.push_back(path("arm", {wp(0, {0, 0}), wp(1, {1, 0.5})}));
  p.agents.push_back(path("box", {wp(0, {1, 2}), wp(8, {9, 2})}));
  p.agents.push_back(path("agv", {wp(0, {2, 8, 3.0}), wp(1, {2, 8, -3.0})}));
  p.agents.push_back(path("drone", {wp(0, {8, 8, 1, 0}), wp(2, {8, 6, 1.5, 0})}));
  const ValidationReport r = validate_plan(s, p);
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
  EXPECT_EQ(r.samples, 801);
  EXPECT_EQ(r.pair_checks, 801 * 6);
}

// 16 drones stacked in a staircase: neighbours' bounding boxes overlap at every
// sample (so the narrow phase runs) but the spheres stay 0.71 m apart. Its
// speed is measured by benchmarks, not asserted here.
TEST(PlanValidatorLargeTeam, SixteenAgentsThirtySeconds) {
  Scenario s = empty_scenario({31, 10, 1.5});
  s.robot_models["drone"] = drone_model();
  for (int k = 0; k < 4; ++k)
    s.workspace.obstacles.push_back(box_shape({1, 0.5, 1}, {4.0 + 7 * k, 9.5, 0.5}));
  Plan p = solved_plan();
  for (int k = 0; k < 16; ++k) {
    const double y = 0.5 + 0.5 * k;
    const double z = (k % 2) ? 0.9 : 0.4;
    const std::string id = "d" + std::to_string(k);
    s.agents.push_back(make_agent(id, "drone", cfg({0.5, y, z, 0}), cfg({30.5, y, z, 0})));
    p.agents.push_back(path(id, {wp(0, {0.5, y, z, 0}), wp(30, {30.5, y, z, 0})}));
  }
  const ValidationReport r = validate_plan(s, p);
  EXPECT_FALSE(r.violation.has_value()) << first(r).message;
  EXPECT_EQ(r.samples, 3001);
  EXPECT_EQ(r.pair_checks, 3001L * 120);

  // One drone sinks into its lower neighbour near the end: still found.
  p.agents[5].waypoints.back().t = 29.0;
  p.agents[5].waypoints.push_back(wp(30, {30.5, 3.0, 0.4, 0}));
  p.agents[5].waypoints.push_back(wp(31, {30.5, 3.0, 0.9, 0}));
  const Violation v = first(validate_plan(s, p));
  EXPECT_EQ(v.kind, "robot_collision");
  EXPECT_EQ(v.agent, "d4");
  EXPECT_EQ(v.other, "d5");
  EXPECT_GT(v.t, 29.0);
}

}  // namespace
}  // namespace mrmp
