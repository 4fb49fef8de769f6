// Unit tests of the scenario loader: the bundled examples load with the values
// written in them, and every kind of malformed input is rejected with a
// ScenarioError naming the file, the field, the problem and the line.
#include "mrmp/io/scenario_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace mrmp::io {
namespace {

const std::string kExamples = std::string(MRMP_SOURCE_DIR) + "/examples";
const char* const kSource = "inline.yaml";

// A small valid scenario. Tests change one thing in it with `edit`.
const std::string kBase =
    "workspace:\n"
    "  name: unit-cell\n"
    "  bounds: {min: [0, 0, 0], max: [10, 10, 2]}\n"
    "  obstacles:\n"
    "    - {shape: box, size: [1, 2, 1], pose: {xyz: [5, 5, 0.5]}}\n"
    "    - {shape: sphere, radius: 0.5, pose: {xyz: [2, 8, 1]}}\n"
    "    - {shape: cylinder, radius: 0.25, length: 2, pose: {xyz: [8, 2, 1], rpy: [0, 0, 0.3]}}\n"
    "robot_models:\n"
    "  agv:\n"
    "    kind: planar\n"
    "    geometry: [{shape: box, size: [0.8, 0.6, 0.5], pose: {xyz: [0, 0, 0.25]}}]\n"
    "    max_velocity: [1.0, 1.0, 1.5]\n"
    "  drone:\n"
    "    kind: free_flyer\n"
    "    geometry: [{shape: sphere, radius: 0.3}]\n"
    "    max_velocity: [2.0, 2.0, 1.0, 3.0]\n"
    "agents:\n"
    "  - {id: a1, model: agv, start: [1, 1, 0], goal: [9, 9, 1.57]}\n"
    "  - {id: a2, model: drone, start: [1, 9, 1, 0], goal: [9, 1, 1.5, 0]}\n"
    "planner:\n"
    "  time_step: 0.2\n"
    "  seed: 5\n";

// Replaces the single occurrence of `from` in `base` by `to`; fails the test if
// `from` is not there exactly once.
std::string edit(const std::string& base, const std::string& from, const std::string& to) {
  const size_t at = base.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the base text";
  if (at == std::string::npos) return base;
  EXPECT_EQ(base.find(from, at + 1), std::string::npos) << "'" << from << "' occurs more than once";
  std::string out = base;
  out.replace(at, from.size(), to);
  return out;
}

// 1-based number of the only line of `text` containing `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << "'" << needle << "' not in the text";
  EXPECT_EQ(text.find(needle, at + 1), std::string::npos)
      << "'" << needle << "' occurs more than once";
  if (at == std::string::npos) return -1;
  return 1 + static_cast<int>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

Scenario parse(const std::string& text, const std::string& base_dir = kExamples) {
  return parse_scenario(text, kSource, base_dir);
}

// Parses `text`, expecting a ScenarioError for `field` at `line` whose problem
// contains `problem`.
void expect_error(const std::string& text, const std::string& field, const std::string& problem,
                  int line, const std::string& base_dir = kExamples) {
  try {
    parse(text, base_dir);
    ADD_FAILURE() << "no error; expected " << field << ": " << problem;
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), kSource) << what;
    EXPECT_EQ(e.field(), field) << what;
    EXPECT_NE(e.problem().find(problem), std::string::npos) << "problem: " << e.problem();
    EXPECT_EQ(e.line(), line) << what;
    EXPECT_NE(what.find(problem), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(std::string(kSource) + ":" + std::to_string(line)), std::string::npos)
        << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ScenarioError, got another exception: " << e.what();
  }
}

// ------------------------------------------------------------ valid input

TEST(ScenarioLoader, BaseTextParses) {
  const Scenario sc = parse(kBase);
  EXPECT_EQ(sc.source, kSource);
  EXPECT_EQ(sc.workspace.name, "unit-cell");
  EXPECT_EQ(sc.workspace.bounds.min, Vec3(0, 0, 0));
  EXPECT_EQ(sc.workspace.bounds.max, Vec3(10, 10, 2));
  ASSERT_EQ(sc.workspace.obstacles.size(), 3u);
  const Shape& b = sc.workspace.obstacles[0];
  EXPECT_EQ(b.kind, ShapeKind::kBox);
  EXPECT_EQ(b.size, Vec3(1, 2, 1));
  EXPECT_EQ(b.pose.xyz, Vec3(5, 5, 0.5));
  EXPECT_EQ(b.pose.rpy, Vec3(0, 0, 0));
  EXPECT_EQ(sc.workspace.obstacles[1].kind, ShapeKind::kSphere);
  EXPECT_DOUBLE_EQ(sc.workspace.obstacles[1].radius, 0.5);
  const Shape& c = sc.workspace.obstacles[2];
  EXPECT_EQ(c.kind, ShapeKind::kCylinder);
  EXPECT_DOUBLE_EQ(c.radius, 0.25);
  EXPECT_DOUBLE_EQ(c.length, 2.0);
  EXPECT_EQ(c.pose.rpy, Vec3(0, 0, 0.3));

  ASSERT_EQ(sc.robot_models.size(), 2u);
  const RobotModel& agv = *sc.robot_models.at("agv");
  EXPECT_EQ(agv.name(), "agv");
  EXPECT_EQ(agv.kind(), RobotKind::kPlanar);
  EXPECT_EQ(agv.max_velocity(), Eigen::Vector3d(1.0, 1.0, 1.5));
  ASSERT_EQ(agv.shapes().size(), 1u);
  EXPECT_EQ(agv.shapes()[0].shape.size, Vec3(0.8, 0.6, 0.5));
  EXPECT_EQ(agv.shapes()[0].shape.pose.xyz, Vec3(0, 0, 0.25));
  const RobotModel& drone = *sc.robot_models.at("drone");
  EXPECT_EQ(drone.kind(), RobotKind::kFreeFlyer);
  EXPECT_EQ(drone.dof(), 4);

  ASSERT_EQ(sc.agents.size(), 2u);
  EXPECT_EQ(sc.agents[0].id, "a1");
  EXPECT_EQ(sc.agents[0].model, "agv");
  EXPECT_EQ(sc.agents[0].start, Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(sc.agents[0].goal, Eigen::Vector3d(9, 9, 1.57));
  EXPECT_EQ(sc.agents[1].goal, Eigen::Vector4d(9, 1, 1.5, 0));
  // Mobile agents keep the identity mounting.
  EXPECT_TRUE(sc.agents[0].base == Pose());

  EXPECT_DOUBLE_EQ(sc.planner.time_step, 0.2);
  EXPECT_EQ(sc.planner.seed, 5u);
  // Defaults for what the file does not give (docs/formats.md).
  EXPECT_EQ(sc.planner.algorithm, Algorithm::kCbsMp);
  EXPECT_EQ(sc.planner.objective, Objective::kSumOfCosts);
  EXPECT_EQ(sc.planner.conflict_tree_limit, 64);
  EXPECT_DOUBLE_EQ(sc.planner.time_limit, 60.0);
  EXPECT_FALSE(sc.planner.allow_wait);
}

TEST(ScenarioLoader, PlannerSectionIsOptional) {
  const std::string text = kBase.substr(0, kBase.find("planner:"));
  const Scenario sc = parse(text);
  EXPECT_DOUBLE_EQ(sc.planner.time_step, 0.1);
  EXPECT_EQ(sc.planner.seed, 1u);
}

TEST(ScenarioLoader, ImproveRoundsDefaultsToOneAndParses) {
  EXPECT_EQ(parse(kBase).planner.improve_rounds, 1);
  const Scenario off =
      parse(edit(kBase, "  seed: 5\n", "  seed: 5\n  mode: focal\n  focal: {improve_rounds: 0}\n"));
  EXPECT_EQ(off.planner.improve_rounds, 0);
}

TEST(ScenarioLoader, SplitIntervalDefaultsToTenAndParses) {
  EXPECT_EQ(parse(kBase).planner.split_interval, 10);
  const Scenario arms = parse(edit(
      kBase, "  seed: 5\n", "  seed: 5\n  mode: focal\n  experimental: {split_interval: 40}\n"));
  EXPECT_EQ(arms.planner.split_interval, 40);
}

TEST(ScenarioLoader, LazyEdgesDefaultsToOffAndParses) {
  EXPECT_FALSE(parse(kBase).planner.lazy_edges);
  const Scenario lazy = parse(edit(kBase, "  seed: 5\n", "  seed: 5\n  lazy_edges: true\n"));
  EXPECT_TRUE(lazy.planner.lazy_edges);
}

TEST(ScenarioLoader, ThreadsDefaultToOneAndParse) {
  EXPECT_EQ(parse(kBase).planner.threads, 1);
  EXPECT_EQ(parse(edit(kBase, "  seed: 5\n", "  seed: 5\n  threads: 2\n")).planner.threads, 2);
  EXPECT_EQ(parse(kBase).planner.portfolio, 1);
  EXPECT_EQ(parse(edit(kBase, "  seed: 5\n", "  seed: 5\n  experimental: {portfolio: 2}\n"))
                .planner.portfolio,
            2);
}

TEST(ScenarioLoader, EveryBundledExampleLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kExamples)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    Scenario sc;
    EXPECT_NO_THROW(sc = load_scenario(entry.path().string())) << entry.path();
    EXPECT_EQ(sc.source, entry.path().string());
    EXPECT_FALSE(sc.agents.empty());
    EXPECT_FALSE(sc.robot_models.empty());
    for (const Agent& a : sc.agents) {
      ASSERT_TRUE(sc.robot_models.count(a.model)) << a.id;
      const int dof = sc.robot_models.at(a.model)->dof();
      EXPECT_EQ(a.start.size(), dof) << a.id;
      EXPECT_EQ(a.goal.size(), dof) << a.id;
    }
  }
  EXPECT_GE(count, 4);  // demo, crossing-8, two-arms, heterogeneous
}

TEST(ScenarioLoader, DemoExample) {
  const Scenario sc = load_scenario(kExamples + "/demo.yaml");
  EXPECT_EQ(sc.workspace.name, "demo-warehouse");
  EXPECT_EQ(sc.workspace.bounds.max, Vec3(10, 8, 3));
  ASSERT_EQ(sc.workspace.obstacles.size(), 3u);
  EXPECT_EQ(sc.workspace.obstacles[0].kind, ShapeKind::kBox);
  EXPECT_EQ(sc.workspace.obstacles[1].kind, ShapeKind::kCylinder);
  // The mesh, resolved against the scenario's directory and loaded.
  const Shape& mesh = sc.workspace.obstacles[2];
  EXPECT_EQ(mesh.kind, ShapeKind::kMesh);
  ASSERT_TRUE(mesh.mesh);
  EXPECT_EQ(mesh.mesh->triangles.size(), 12u);
  EXPECT_EQ(mesh.scale, Vec3(1.5, 0.6, 1.2));
  EXPECT_EQ(mesh.pose.xyz, Vec3(7.5, 0.2, 0));
  EXPECT_TRUE(std::filesystem::equivalent(mesh.mesh_file, kExamples + "/meshes/shelf.stl"))
      << mesh.mesh_file;
  // Scaled unit cube: 0.6 is the thinnest side.
  EXPECT_NEAR(mesh.min_extent(), 0.6, 1e-12);
  EXPECT_EQ(sc.robot_models.size(), 3u);
  EXPECT_EQ(sc.robot_models.at("shuttle")->kind(), RobotKind::kHolonomic2d);
  EXPECT_EQ(sc.robot_models.at("agv")->kind(), RobotKind::kPlanar);
  EXPECT_EQ(sc.robot_models.at("drone")->max_velocity(), Eigen::Vector4d(1.5, 1.5, 1.0, 3.0));
  ASSERT_EQ(sc.agents.size(), 4u);
  EXPECT_EQ(sc.agents[3].id, "drone-1");
  EXPECT_EQ(sc.agents[3].goal, Eigen::Vector4d(9, 1, 2.5, 1.57));
}

TEST(ScenarioLoader, CrossingExample) {
  const Scenario sc = load_scenario(kExamples + "/crossing-8.yaml");
  EXPECT_TRUE(sc.workspace.obstacles.empty());
  ASSERT_EQ(sc.agents.size(), 8u);
  EXPECT_EQ(sc.agents[4].id, "bt-0");
  EXPECT_EQ(sc.agents[4].start, Eigen::Vector2d(1.5, 0.5));
  EXPECT_EQ(sc.planner.algorithm, Algorithm::kCbsMp);
  EXPECT_DOUBLE_EQ(sc.planner.time_limit, 120.0);
}

TEST(ScenarioLoader, HeterogeneousExampleInlineChain) {
  const Scenario sc = load_scenario(kExamples + "/heterogeneous.yaml");
  const RobotModel& crane = *sc.robot_models.at("crane");
  EXPECT_EQ(crane.kind(), RobotKind::kSerialChain);
  ASSERT_EQ(crane.joints().size(), 2u);
  EXPECT_EQ(crane.joints()[0].origin.xyz, Vec3(0, 0, 1.4));
  EXPECT_EQ(crane.joints()[1].axis, Vec3(0, 1, 0));
  EXPECT_DOUBLE_EQ(crane.joints()[0].lower, -3.14);
  EXPECT_DOUBLE_EQ(crane.joints()[1].upper, 1.5);
  EXPECT_EQ(crane.max_velocity(), Eigen::Vector2d(0.8, 1.0));
  ASSERT_EQ(sc.agents.size(), 3u);
  EXPECT_EQ(sc.agents[0].base.xyz, Vec3(5, 4, 0));
  EXPECT_EQ(sc.agents[0].goal, Eigen::Vector2d(2.5, 0.3));
  EXPECT_EQ(sc.workspace.obstacles[1].pose.rpy, Vec3(0, 0, 0.5));
}

TEST(ScenarioLoader, UrdfArmLoadsJointsLimitsAndVelocities) {
  const Scenario sc = load_scenario(kExamples + "/two-arms.yaml");
  const RobotModel& arm = *sc.robot_models.at("arm");
  EXPECT_EQ(arm.kind(), RobotKind::kSerialChain);
  ASSERT_EQ(arm.joints().size(), 2u);
  ASSERT_EQ(arm.dof(), 2);
  // From urdf/planar_arm.urdf: shoulder [-3.1, 3.1] at 1.0 rad/s, elbow [-2.5, 2.5] at 1.5 rad/s.
  EXPECT_EQ(arm.joints()[0].name, "shoulder");
  EXPECT_EQ(arm.joints()[1].name, "elbow");
  EXPECT_DOUBLE_EQ(arm.joints()[0].lower, -3.1);
  EXPECT_DOUBLE_EQ(arm.joints()[0].upper, 3.1);
  EXPECT_DOUBLE_EQ(arm.joints()[1].lower, -2.5);
  EXPECT_DOUBLE_EQ(arm.joints()[1].upper, 2.5);
  EXPECT_EQ(arm.max_velocity(), Eigen::Vector2d(1.0, 1.5));
  EXPECT_EQ(arm.joints()[0].axis, Vec3(0, 0, 1));
  // Base cylinder, upper arm box, forearm box (the tool link has no collision).
  ASSERT_EQ(arm.shapes().size(), 3u);
  EXPECT_EQ(arm.shapes()[0].frame, -1);
  EXPECT_EQ(arm.shapes()[0].shape.kind, ShapeKind::kCylinder);
  EXPECT_EQ(arm.shapes()[1].frame, 0);
  EXPECT_EQ(arm.shapes()[2].frame, 1);
  EXPECT_EQ(arm.shapes()[2].shape.size, Vec3(0.8, 0.12, 0.12));

  // Forward kinematics on arm-left's base (2, 3, 0) at q = (pi/2, 0): the shoulder at
  // z = 0.5 points the arm along +y; upper arm centre 0.5 out, forearm centre 1.0 + 0.4 out.
  ASSERT_EQ(sc.agents.size(), 2u);
  EXPECT_EQ(sc.agents[0].base.xyz, Vec3(2, 3, 0));
  EXPECT_DOUBLE_EQ(sc.agents[1].base.rpy.z(), 3.14159);
  std::vector<Transform> t;
  arm.shape_transforms(Eigen::Vector2d(M_PI / 2, 0), sc.agents[0].base.transform(), &t);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_TRUE(t[0].translation().isApprox(Vec3(2, 3, 0.2), 1e-9)) << t[0].translation().transpose();
  EXPECT_TRUE(t[1].translation().isApprox(Vec3(2, 3.5, 0.5), 1e-9))
      << t[1].translation().transpose();
  EXPECT_TRUE(t[2].translation().isApprox(Vec3(2, 4.4, 0.5), 1e-9))
      << t[2].translation().transpose();
  // Elbow bent by -pi/2: the forearm turns from +y to +x, centre (2 + 0.4, 3 + 1.0, 0.5).
  arm.shape_transforms(Eigen::Vector2d(M_PI / 2, -M_PI / 2), sc.agents[0].base.transform(), &t);
  EXPECT_TRUE(t[2].translation().isApprox(Vec3(2.4, 4, 0.5), 1e-9))
      << t[2].translation().transpose();
  EXPECT_TRUE(sc.planner.allow_wait);
}

TEST(ScenarioLoader, UrdfVelocityOverride) {
  const std::string text =
      "workspace: {name: w, bounds: {min: [0, 0, 0], max: [6, 6, 2]}}\n"
      "robot_models:\n"
      "  arm: {kind: serial_chain, urdf: urdf/planar_arm.urdf, base_link: base_link, tip_link: "
      "tool,\n"
      "        max_velocity: [0.5, 0.25]}\n"
      "agents:\n"
      "  - {id: a, model: arm, base: {xyz: [3, 3, 0]}, start: [0, 0], goal: [1, 1]}\n";
  const Scenario sc = parse(text);
  EXPECT_EQ(sc.robot_models.at("arm")->max_velocity(), Eigen::Vector2d(0.5, 0.25));
}

TEST(ScenarioLoader, MeshObstacleInline) {
  const std::string text = edit(
      kBase, "  obstacles:\n",
      "  obstacles:\n"
      "    - {shape: mesh, file: meshes/shelf.stl, scale: [2, 1, 0.5], pose: {xyz: [3, 3, 0]}}\n");
  const Scenario sc = parse(text);
  ASSERT_EQ(sc.workspace.obstacles.size(), 4u);
  const Shape& m = sc.workspace.obstacles[0];
  EXPECT_EQ(m.kind, ShapeKind::kMesh);
  ASSERT_TRUE(m.mesh);
  EXPECT_EQ(m.mesh->triangles.size(), 12u);
  EXPECT_EQ(m.scale, Vec3(2, 1, 0.5));
  EXPECT_NEAR(m.min_extent(), 0.5, 1e-12);
  // Unit cube scaled by (2, 1, 0.5): farthest vertex from the origin at (2, 1, 0.5).
  EXPECT_NEAR(m.bounding_radius(), std::sqrt(4 + 1 + 0.25), 1e-12);
}

// ------------------------------------------------------------ errors

TEST(ScenarioErrors, MissingField) {
  const std::string text = edit(kBase, ", goal: [9, 9, 1.57]}", "}");
  expect_error(text, "agents[0].goal", "missing required field", line_of(text, "id: a1"));
}

TEST(ScenarioErrors, MissingWorkspaceName) {
  const std::string text = edit(kBase, "  name: unit-cell\n", "");
  expect_error(text, "workspace.name", "missing required field", line_of(text, "bounds:"));
}

TEST(ScenarioErrors, UnknownKind) {
  const std::string text = edit(kBase, "kind: planar", "kind: planr");
  expect_error(text, "robot_models.agv.kind", "unknown kind 'planr'", line_of(text, "planr"));
}

TEST(ScenarioErrors, WrongDimension) {
  // A planar model has 3 degrees of freedom; the start gives 2 values.
  const std::string text = edit(kBase, "start: [1, 1, 0]", "start: [1, 1]");
  expect_error(text, "agents[0].start", "expected 3 values", line_of(text, "id: a1"));
}

TEST(ScenarioErrors, WrongVelocityCount) {
  const std::string text = edit(kBase, "max_velocity: [1.0, 1.0, 1.5]", "max_velocity: [1.0, 1.0]");
  expect_error(text, "robot_models.agv.max_velocity", "expected 3 values",
               line_of(text, "max_velocity: [1.0, 1.0]"));
}

TEST(ScenarioErrors, NaNValue) {
  const std::string text = edit(kBase, "goal: [9, 9, 1.57]", "goal: [9, .nan, 1.57]");
  expect_error(text, "agents[0].goal[1]", "NaN", line_of(text, ".nan"));
}

TEST(ScenarioErrors, InfValue) {
  const std::string text = edit(kBase, "max: [10, 10, 2]", "max: [10, 10, .inf]");
  expect_error(text, "workspace.bounds.max[2]", "Inf", line_of(text, ".inf"));
}

TEST(ScenarioErrors, NegativeInfInPose) {
  const std::string text = edit(kBase, "xyz: [2, 8, 1]", "xyz: [2, -.inf, 1]");
  expect_error(text, "workspace.obstacles[1].pose.xyz[1]", "Inf", line_of(text, "-.inf"));
}

TEST(ScenarioErrors, NegativeBoxSize) {
  const std::string text = edit(kBase, "size: [1, 2, 1]", "size: [-1, 2, 1]");
  expect_error(text, "workspace.obstacles[0].size[0]", "must be positive",
               line_of(text, "size: [-1, 2, 1]"));
}

TEST(ScenarioErrors, ZeroBoxSizeOfRobot) {
  const std::string text = edit(kBase, "size: [0.8, 0.6, 0.5]", "size: [0.8, 0, 0.5]");
  expect_error(text, "robot_models.agv.geometry[0].size[1]", "must be positive",
               line_of(text, "size: [0.8, 0, 0.5]"));
}

TEST(ScenarioErrors, NegativeRadius) {
  const std::string text = edit(kBase, "radius: 0.5", "radius: -0.5");
  expect_error(text, "workspace.obstacles[1].radius", "must be positive",
               line_of(text, "radius: -0.5"));
}

TEST(ScenarioErrors, NegativeCylinderLength) {
  const std::string text = edit(kBase, "length: 2", "length: -2");
  expect_error(text, "workspace.obstacles[2].length", "must be positive",
               line_of(text, "length: -2"));
}

TEST(ScenarioErrors, UnknownModel) {
  const std::string text = edit(kBase, "model: drone", "model: dron");
  expect_error(text, "agents[1].model", "unknown model 'dron'", line_of(text, "model: dron"));
}

TEST(ScenarioErrors, DuplicateAgentId) {
  const std::string text = edit(kBase, "id: a2", "id: a1");
  expect_error(text, "agents[1].id", "duplicate agent id 'a1'",
               line_of(text, "model: drone, start"));
}

TEST(ScenarioErrors, MissingMeshFile) {
  const std::string text =
      edit(kBase, "  obstacles:\n",
           "  obstacles:\n"
           "    - {shape: mesh, file: meshes/no_such_shelf.stl, pose: {xyz: [3, 3, 0]}}\n");
  expect_error(text, "workspace.obstacles[0].file", "mesh file not found",
               line_of(text, "no_such_shelf"));
}

TEST(ScenarioErrors, MeshPathResolvesAgainstBaseDir) {
  // The same valid relative path fails from a directory that does not hold it.
  const std::string text = edit(kBase, "  obstacles:\n",
                                "  obstacles:\n"
                                "    - {shape: mesh, file: meshes/shelf.stl}\n");
  EXPECT_NO_THROW(parse(text, kExamples));
  expect_error(text, "workspace.obstacles[0].file", "mesh file not found",
               line_of(text, "meshes/shelf.stl"), std::string(MRMP_SOURCE_DIR) + "/tests");
}

TEST(ScenarioErrors, UnknownFieldTypo) {
  const std::string text = edit(kBase, "goal: [9, 9, 1.57]", "gaol: [9, 9, 1.57]");
  expect_error(text, "agents[0].gaol", "unknown field", line_of(text, "gaol"));
}

TEST(ScenarioErrors, UnknownTopLevelField) {
  const std::string text = edit(kBase, "planner:\n", "planer:\n");
  expect_error(text, "planer", "unknown field", line_of(text, "planer:"));
}

TEST(ScenarioErrors, UnknownFieldInShape) {
  const std::string text = edit(kBase, "radius: 0.5,", "radius: 0.5, colour: red,");
  expect_error(text, "workspace.obstacles[1].colour", "unknown field", line_of(text, "colour"));
}

TEST(ScenarioErrors, UnknownShape) {
  const std::string text = edit(kBase, "shape: sphere, radius: 0.5", "shape: sphear, radius: 0.5");
  expect_error(text, "workspace.obstacles[1].shape", "unknown shape 'sphear'",
               line_of(text, "sphear"));
}

TEST(ScenarioErrors, MissingUrdfFile) {
  const std::string text =
      "workspace: {name: w, bounds: {min: [0, 0, 0], max: [6, 6, 2]}}\n"
      "robot_models:\n"
      "  arm:\n"
      "    kind: serial_chain\n"
      "    urdf: urdf/no_such_arm.urdf\n"
      "    base_link: base_link\n"
      "    tip_link: tool\n"
      "agents:\n"
      "  - {id: a, model: arm, base: {xyz: [3, 3, 0]}, start: [0, 0], goal: [1, 1]}\n";
  expect_error(text, "robot_models.arm.urdf", "URDF file not found", line_of(text, "no_such_arm"));
}

TEST(ScenarioErrors, UnknownUrdfLink) {
  const std::string text =
      "workspace: {name: w, bounds: {min: [0, 0, 0], max: [6, 6, 2]}}\n"
      "robot_models:\n"
      "  arm:\n"
      "    kind: serial_chain\n"
      "    urdf: urdf/planar_arm.urdf\n"
      "    base_link: base_link\n"
      "    tip_link: gripper\n"
      "agents:\n"
      "  - {id: a, model: arm, base: {xyz: [3, 3, 0]}, start: [0, 0], goal: [1, 1]}\n";
  expect_error(text, "robot_models.arm.urdf", "gripper", line_of(text, "urdf:"));
}

TEST(ScenarioErrors, BoundsMinNotBelowMax) {
  const std::string text = edit(kBase, "max: [10, 10, 2]", "max: [10, 0, 2]");
  expect_error(text, "workspace.bounds", "min must be below max", line_of(text, "bounds:"));
}

TEST(ScenarioErrors, UnknownAlgorithm) {
  const std::string text = edit(kBase, "  seed: 5\n", "  seed: 5\n  algorithm: a-star\n");
  expect_error(text, "planner.algorithm", "unknown algorithm 'a-star'", line_of(text, "a-star"));
}

// A planner option `key: value` added to kBase (a dotted key in its block,
// `focal.improve_rounds` as `focal: {improve_rounds: ...}`) is refused, at
// its line, with the mode `mode` when given.
void expect_planner_error(const std::string& key, const std::string& value,
                          const std::string& problem, const std::string& mode = "") {
  const size_t dot = key.find('.');
  const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
  const std::string line = dot == std::string::npos
                               ? "  " + key + ": " + value + "\n"
                               : "  " + key.substr(0, dot) + ": {" + leaf + ": " + value + "}\n";
  const std::string text = edit(
      kBase, "  seed: 5\n", "  seed: 5\n" + (mode.empty() ? "" : "  mode: " + mode + "\n") + line);
  expect_error(text, "planner." + key, problem, line_of(text, leaf + ": "));
}

TEST(ScenarioErrors, NegativeImproveRounds) {
  expect_planner_error("focal.improve_rounds", "-1", "must be at least 0", "focal");
}

TEST(ScenarioErrors, LazyEdgesNotABoolean) {
  expect_planner_error("lazy_edges", "often", "expected true or false");
}

TEST(ScenarioErrors, ThreadsOutOfRange) {
  expect_planner_error("threads", "0", "must be at least 1");
  expect_planner_error("threads", "65", "must be at most 64");
  expect_planner_error("experimental.portfolio", "0", "must be at least 1");
  expect_planner_error("experimental.portfolio", "65", "must be at most 64");
}

TEST(ScenarioErrors, SplitIntervalOutOfRange) {
  expect_planner_error("experimental.split_interval", "0", "must be at least 1", "focal");
  expect_planner_error("experimental.split_interval", "3000000000", "must be at most 100000",
                       "focal");
}

TEST(ScenarioErrors, CountsPastIntMaxAreRefusedNotWrapped) {
  // 5e9 cast to int is 705032704: a huge roadmap instead of an error.
  expect_planner_error("roadmap.samples", "5000000000", "must be at most 2147483647");
  expect_planner_error("conflict_tree_limit", "3000000000", "must be at most 2147483647");
}

// The option model: an option the mode ignores, an option of the earlier
// flat layout, an unknown mode, and the focal mode's defaults.
TEST(ScenarioErrors, AnOptionTheModeIgnoresIsRefused) {
  expect_planner_error("focal.suboptimality", "1.2",
                       "used only in focal mode (planner.mode is exact)");
  expect_planner_error("experimental.split_interval", "5", "used only in focal mode");
  expect_planner_error("experimental.certify_limit", "5",
                       "used only in exact mode (planner.mode is focal)", "focal");
  expect_planner_error("suboptimality", "1.2",
                       "unknown field: it moved to planner.focal.suboptimality");
  expect_planner_error("mode", "fast", "unknown mode 'fast' (expected exact, focal or anytime)");
  expect_planner_error("focal.suboptimality", "1", "must be above 1", "focal");
  expect_planner_error("focal.nonsense", "1", "unknown field", "focal");
}

TEST(ScenarioLoader, FocalModeDefaultsAndTheLowLevelFollowsTheBound) {
  const Scenario focal = parse(edit(kBase, "  seed: 5\n", "  seed: 5\n  mode: focal\n"));
  EXPECT_EQ(focal.planner.mode, PlannerMode::kFocal);
  EXPECT_DOUBLE_EQ(focal.planner.suboptimality, kDefaultFocalBound);
  EXPECT_DOUBLE_EQ(focal.planner.low_level_suboptimality, kDefaultFocalBound);
  const Scenario w = parse(
      edit(kBase, "  seed: 5\n", "  seed: 5\n  mode: focal\n  focal: {suboptimality: 1.3}\n"));
  EXPECT_DOUBLE_EQ(w.planner.suboptimality, 1.3);
  EXPECT_DOUBLE_EQ(w.planner.low_level_suboptimality, 1.3);
  const Scenario both = parse(edit(
      kBase, "  seed: 5\n",
      "  seed: 5\n  mode: focal\n  focal: {suboptimality: 1.3, low_level_suboptimality: 1}\n"));
  EXPECT_DOUBLE_EQ(both.planner.low_level_suboptimality, 1.0);
  const Scenario exact = parse(kBase);
  EXPECT_EQ(exact.planner.mode, PlannerMode::kExact);
  EXPECT_DOUBLE_EQ(exact.planner.suboptimality, 1.0);
}

TEST(ScenarioErrors, NotANumber) {
  const std::string text = edit(kBase, "time_step: 0.2", "time_step: fast");
  expect_error(text, "planner.time_step", "expected a number", line_of(text, "fast"));
}

TEST(ScenarioErrors, JointLimitsReversed) {
  const std::string text =
      "workspace: {name: w, bounds: {min: [0, 0, 0], max: [6, 6, 2]}}\n"
      "robot_models:\n"
      "  crane:\n"
      "    kind: serial_chain\n"
      "    joints:\n"
      "      - {axis: [0, 0, 1], limits: [1.0, -1.0], max_velocity: 1.0,\n"
      "         link: [{shape: box, size: [1, 0.1, 0.1], pose: {xyz: [0.5, 0, 0]}}]}\n"
      "agents:\n"
      "  - {id: c, model: crane, base: {xyz: [3, 3, 0]}, start: [0], goal: [0.5]}\n";
  expect_error(text, "robot_models.crane.joints[0].limits", "lower limit must be below upper",
               line_of(text, "limits"));
}

TEST(ScenarioErrors, YamlSyntaxError) {
  const std::string text = edit(kBase, "goal: [9, 9, 1.57]}", "goal: [9, 9, 1.57}");
  try {
    parse(text);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), kSource);
    EXPECT_NE(std::string(e.what()).find("YAML"), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
  }
}

TEST(ScenarioErrors, MissingFileNamesIt) {
  const std::string path = kExamples + "/no_such_scenario.yaml";
  try {
    load_scenario(path);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mrmp::io
