// Unit tests of the collision layer: ValidityChecker against hand-computed
// contacts and bounds, robots_collide, MotionValidator and the default motion
// resolution, mesh obstacles and concurrent use of one checker.
#include "mrmp/core/collision.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "mrmp/io/mesh_loader.h"
#include "test_util.h"

namespace mrmp {
namespace {

constexpr double kGap = 1e-3;
const double kHalfDiag = 0.5 * std::sqrt(2.0);  // half-diagonal of a unit square: 0.70711

using test::box;

using test::sphere;

Shape cylinder(double r, double length, const Vec3& xyz, const Vec3& rpy = Vec3::Zero()) {
  Shape s = make_cylinder(r, length, xyz);
  s.pose.rpy = rpy;
  return s;
}

Shape shelf_mesh(const Vec3& xyz, const Vec3& scale = Vec3::Ones()) {
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh_file = std::string(MRMP_SOURCE_DIR) + "/examples/meshes/shelf.stl";
  s.mesh = io::load_mesh(s.mesh_file);
  s.scale = scale;
  s.pose.xyz = xyz;
  return s;
}

using test::cfg;

Workspace workspace(const Vec3& lo, const Vec3& hi, std::vector<Shape> obstacles) {
  Workspace ws;
  ws.name = "test";
  ws.bounds = {lo, hi};
  ws.obstacles = std::move(obstacles);
  return ws;
}

// 10 x 10 m floor, 2 m high, open below z = 0 only where a test says so.
Workspace room(std::vector<Shape> obstacles) {
  return workspace(Vec3(0, 0, 0), Vec3(10, 10, 2), std::move(obstacles));
}

std::shared_ptr<const RobotModel> holonomic_box(double side) {
  return std::make_shared<const RobotModel>(
      "shuttle", RobotKind::kHolonomic2d,
      std::vector<Shape>{box(side, side, 0.5, Vec3(0, 0, 0.25))}, std::vector<Joint>{},
      cfg({1, 1}));
}

// A 1 x 1 m square robot resting on the floor (z in [0, 0.5]).
std::shared_ptr<const RobotModel> planar_square() {
  return std::make_shared<const RobotModel>("agv", RobotKind::kPlanar,
                                            std::vector<Shape>{box(1, 1, 0.5, Vec3(0, 0, 0.25))},
                                            std::vector<Joint>{}, cfg({1, 1, 1}));
}

std::shared_ptr<const RobotModel> flyer(std::vector<Shape> geometry) {
  return std::make_shared<const RobotModel>("drone", RobotKind::kFreeFlyer, std::move(geometry),
                                            std::vector<Joint>{}, cfg({1, 1, 1, 1}));
}

// A slewing boom (2 m along x from a joint 0.5 m above the base) and a 1 m link
// hanging from its end on a y-axis joint.
std::shared_ptr<const RobotModel> crane() {
  Joint j0;
  j0.origin.xyz = Vec3(0, 0, 0.5);
  j0.axis = Vec3::UnitZ();
  j0.lower = -3.0;
  j0.upper = 3.0;
  j0.link = {box(2.0, 0.2, 0.2, Vec3(1.0, 0, 0))};
  Joint j1;
  j1.origin.xyz = Vec3(2.0, 0, 0);
  j1.axis = Vec3::UnitY();
  j1.lower = -1.5;
  j1.upper = 1.25;
  j1.link = {box(0.2, 0.2, 1.0, Vec3(0, 0, -0.5))};
  return std::make_shared<const RobotModel>("crane", RobotKind::kSerialChain, std::vector<Shape>{},
                                            std::vector<Joint>{j0, j1}, cfg({1, 1}));
}

struct Rig {
  std::shared_ptr<const CollisionWorld> world;
  std::shared_ptr<const MountedRobot> robot;
  std::shared_ptr<const ValidityChecker> checker;
};

Rig make(const Workspace& ws, std::shared_ptr<const RobotModel> model, const Pose& base = Pose()) {
  Rig s;
  s.world = std::make_shared<const CollisionWorld>(ws);
  s.robot = std::make_shared<const MountedRobot>(std::move(model), base);
  s.checker = std::make_shared<const ValidityChecker>(s.world, s.robot);
  return s;
}

Pose at(const Vec3& xyz, const Vec3& rpy = Vec3::Zero()) {
  Pose p;
  p.xyz = xyz;
  p.rpy = rpy;
  return p;
}

#define EXPECT_VALIDITY(checker, q, expected) \
  EXPECT_STREQ(to_string((checker).check(q)), to_string(expected)) << "q = " << (q).transpose()

// ------------------------------------------------------------ obstacles

TEST(ValidityChecker, BoxAgainstBoxObstacleByOneMillimetre) {
  // Obstacle x in [4.5, 5.5], y in [4.5, 5.5], z in [0, 1]; the robot is 0.5 wide (half 0.25).
  const Rig s = make(room({box(1, 1, 1, Vec3(5, 5, 0.5))}), holonomic_box(0.5));
  // Approaching from -x: robot x max = x + 0.25 against the face at 4.5.
  EXPECT_VALIDITY(*s.checker, cfg({4.25 + kGap, 5}), Validity::kObstacle);
  EXPECT_VALIDITY(*s.checker, cfg({4.25 - kGap, 5}), Validity::kValid);
  // From +y: robot y min = y - 0.25 against the face at 5.5.
  EXPECT_VALIDITY(*s.checker, cfg({5, 5.75 - kGap}), Validity::kObstacle);
  EXPECT_VALIDITY(*s.checker, cfg({5, 5.75 + kGap}), Validity::kValid);
  // Diagonally at the corner (4.5, 4.5): overlapping in both axes, then clear in one.
  EXPECT_VALIDITY(*s.checker, cfg({4.25 + kGap, 4.25 + kGap}), Validity::kObstacle);
  EXPECT_VALIDITY(*s.checker, cfg({4.25 + kGap, 4.25 - kGap}), Validity::kValid);
  // Far away, and deep inside.
  EXPECT_VALIDITY(*s.checker, cfg({1, 1}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({5, 5}), Validity::kObstacle);
}

TEST(ValidityChecker, FlyingBoxAboveBoxObstacle) {
  // Obstacle top at z = 1; a 0.5 m flying cube has its bottom at z - 0.25.
  const Rig s = make(room({box(1, 1, 1, Vec3(5, 5, 0.5))}), flyer({box(0.5, 0.5, 0.5)}));
  EXPECT_VALIDITY(*s.checker, cfg({5, 5, 1.25 - kGap, 0}), Validity::kObstacle);
  EXPECT_VALIDITY(*s.checker, cfg({5, 5, 1.25 + kGap, 0}), Validity::kValid);
  // Yaw does not change the vertical extent of the cube.
  EXPECT_VALIDITY(*s.checker, cfg({5, 5, 1.25 + kGap, 0.7}), Validity::kValid);
}

TEST(ValidityChecker, RotatedRobotCornerReachesObstacle) {
  // The robot is a unit square at (3, 5): its faces are 0.5 from the centre, its corners 0.7071.
  // Obstacle A's face is at x = 3.6 (0.6 from the centre), across y = 5.
  const Rig a = make(room({box(1, 0.2, 0.5, Vec3(4.1, 5, 0.25))}), planar_square());
  EXPECT_VALIDITY(*a.checker, cfg({3, 5, 0}), Validity::kValid);  // face at 3.5: 0.1 short
  EXPECT_VALIDITY(*a.checker, cfg({3, 5, M_PI / 4}),
                  Validity::kObstacle);  // corner at 3.707: 0.107 in
  EXPECT_VALIDITY(*a.checker, cfg({3, 5, -M_PI / 4}), Validity::kObstacle);
  EXPECT_VALIDITY(*a.checker, cfg({3, 5, 3 * M_PI / 4}), Validity::kObstacle);
  EXPECT_VALIDITY(*a.checker, cfg({3, 5, M_PI / 2}), Validity::kValid);
  // Obstacle B covers [3.45, 3.65] x [5.45, 5.65]: it overlaps the axis-aligned
  // square's corner region, but at yaw pi/4 the square is the diamond
  // |dx| + |dy| <= 0.7071 and B's nearest point has |dx| + |dy| = 0.9.
  const Rig b = make(room({box(0.2, 0.2, 0.5, Vec3(3.55, 5.55, 0.25))}), planar_square());
  EXPECT_VALIDITY(*b.checker, cfg({3, 5, 0}), Validity::kObstacle);
  EXPECT_VALIDITY(*b.checker, cfg({3, 5, M_PI / 4}), Validity::kValid);
  EXPECT_VALIDITY(*b.checker, cfg({3, 5, M_PI / 2}), Validity::kObstacle);
}

TEST(ValidityChecker, RotatedObstacleCornerReachesRobot) {
  // A unit square obstacle at (5, 5) turned by pi/4: its corner reaches x = 5 - 0.7071 = 4.2929
  // at y = 5 (an axis-aligned one would reach 4.5). The robot's face is at x + 0.25.
  const Rig s =
      make(room({box(1, 1, 0.5, Vec3(5, 5, 0.25), Vec3(0, 0, M_PI / 4))}), holonomic_box(0.5));
  EXPECT_VALIDITY(*s.checker, cfg({5 - kHalfDiag - 0.25 - kGap, 5}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({5 - kHalfDiag - 0.25 + kGap, 5}), Validity::kObstacle);
  // At (4.3, 4.3) the robot covers [4.05, 4.55]^2, overlapping an axis-aligned obstacle's
  // corner region [4.5, 4.55]^2; the rotated obstacle is the diamond |dx| + |dy| <= 0.7071
  // around (5, 5), and the robot's nearest corner (4.55, 4.55) has |dx| + |dy| = 0.9.
  EXPECT_VALIDITY(*s.checker, cfg({4.3, 4.3}), Validity::kValid);
  const Rig aligned = make(room({box(1, 1, 0.5, Vec3(5, 5, 0.25))}), holonomic_box(0.5));
  EXPECT_VALIDITY(*aligned.checker, cfg({4.3, 4.3}), Validity::kObstacle);
  // At y = 4.0 (robot y up to 4.25), the rotated obstacle's lowest corner is at y = 4.2929.
  EXPECT_VALIDITY(*s.checker, cfg({5, 4.0}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({5, 5 - kHalfDiag - 0.25 + kGap}), Validity::kObstacle);
}

TEST(ValidityChecker, SphereAgainstUprightCylinder) {
  // Cylinder radius 0.3, z in [0, 2], axis at (5, 5); sphere radius 0.3: contact at centre distance
  // 0.6.
  const Rig s = make(workspace(Vec3(0, 0, 0), Vec3(10, 10, 4), {cylinder(0.3, 2, Vec3(5, 5, 1))}),
                     flyer({sphere(0.3)}));
  EXPECT_VALIDITY(*s.checker, cfg({5.6 - kGap, 5, 1, 0}), Validity::kObstacle);
  EXPECT_VALIDITY(*s.checker, cfg({5.6 + kGap, 5, 1, 0}), Validity::kValid);
  // Over the top face (z = 2).
  EXPECT_VALIDITY(*s.checker, cfg({5, 5, 2.3 - kGap, 0}), Validity::kObstacle);
  EXPECT_VALIDITY(*s.checker, cfg({5, 5, 2.3 + kGap, 0}), Validity::kValid);
  // Diagonally: 0.601 from the axis at 45 degrees is clear of a round cylinder (it would
  // be inside its square bounding box, which reaches 0.6 * sqrt(2) = 0.85 along the diagonal).
  const double d = (0.6 + kGap) / std::sqrt(2.0);
  EXPECT_VALIDITY(*s.checker, cfg({5 + d, 5 + d, 1, 0}), Validity::kValid);
  const double e = (0.6 - kGap) / std::sqrt(2.0);
  EXPECT_VALIDITY(*s.checker, cfg({5 - e, 5 + e, 1, 0}), Validity::kObstacle);
}

TEST(ValidityChecker, SphereAgainstLyingCylinder) {
  // Pitch pi/2 turns the cylinder's axis onto x: it spans x in [4, 6], radius 0.3 around (y, z) =
  // (5, 1).
  const Rig s = make(workspace(Vec3(0, 0, 0), Vec3(10, 10, 4),
                               {cylinder(0.3, 2, Vec3(5, 5, 1), Vec3(0, M_PI / 2, 0))}),
                     flyer({sphere(0.3)}));
  EXPECT_VALIDITY(*s.checker, cfg({5, 5.6 - kGap, 1, 0}), Validity::kObstacle);
  EXPECT_VALIDITY(*s.checker, cfg({5, 5.6 + kGap, 1, 0}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({5, 5, 1.6 - kGap, 0}), Validity::kObstacle);
  EXPECT_VALIDITY(*s.checker, cfg({5, 5, 1.6 + kGap, 0}), Validity::kValid);
  // Past the end cap at x = 6.
  EXPECT_VALIDITY(*s.checker, cfg({6.3 - kGap, 5, 1, 0}), Validity::kObstacle);
  EXPECT_VALIDITY(*s.checker, cfg({6.3 + kGap, 5, 1, 0}), Validity::kValid);
  // An upright cylinder would reach z = 2; this one only z = 1.3.
  EXPECT_VALIDITY(*s.checker, cfg({5, 5, 1.9, 0}), Validity::kValid);
}

TEST(ValidityChecker, MountedChainAgainstObstacle) {
  // Crane on a base at (5, 5, 1.2): the boom spans 2 m from (5, 5, 1.7) along the slew direction.
  // A small cube at (5, 6.5, 1.7) is hit when the boom points along +y (q0 = pi/2) only.
  const Rig s =
      make(workspace(Vec3(0, 0, 0), Vec3(10, 10, 4), {box(0.2, 0.2, 0.2, Vec3(5, 6.5, 1.7))}),
           crane(), at(Vec3(5, 5, 1.2)));
  EXPECT_VALIDITY(*s.checker, cfg({0, 0}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({M_PI / 2, 0}), Validity::kObstacle);
  EXPECT_VALIDITY(*s.checker, cfg({-M_PI / 2, 0}), Validity::kValid);
  // Mounted turned by pi/2, q0 = 0 points the boom along +y too.
  const Rig t =
      make(workspace(Vec3(0, 0, 0), Vec3(10, 10, 4), {box(0.2, 0.2, 0.2, Vec3(5, 6.5, 1.7))}),
           crane(), at(Vec3(5, 5, 1.2), Vec3(0, 0, M_PI / 2)));
  EXPECT_VALIDITY(*t.checker, cfg({0, 0}), Validity::kObstacle);
  EXPECT_VALIDITY(*t.checker, cfg({-M_PI / 2, 0}), Validity::kValid);
}

// ------------------------------------------------------------ mesh obstacles

TEST(ValidityChecker, LoadedShelfMeshIsAUnitCube) {
  const auto mesh = io::load_mesh(std::string(MRMP_SOURCE_DIR) + "/examples/meshes/shelf.stl");
  ASSERT_TRUE(mesh);
  EXPECT_EQ(mesh->triangles.size(), 12u);  // 6 faces, 2 triangles each
  ASSERT_FALSE(mesh->vertices.empty());
  for (const Vec3& v : mesh->vertices) {
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(v[i] == 0.0 || v[i] == 1.0) << v.transpose();
  }
  EXPECT_THROW(io::load_mesh(std::string(MRMP_SOURCE_DIR) + "/examples/meshes/no_such.stl"),
               std::runtime_error);
}

TEST(ValidityChecker, MeshObstacleHitAndMissed) {
  // The unit cube placed at (3, 3, 0) spans [3, 4] x [3, 4] x [0, 1].
  const Rig s = make(room({shelf_mesh(Vec3(3, 3, 0))}), holonomic_box(0.5));
  EXPECT_VALIDITY(*s.checker, cfg({2.75 + kGap, 3.5}), Validity::kObstacle);  // x max 3.001
  EXPECT_VALIDITY(*s.checker, cfg({2.75 - kGap, 3.5}), Validity::kValid);     // x max 2.999
  EXPECT_VALIDITY(*s.checker, cfg({3.5, 4.25 - kGap}), Validity::kObstacle);
  EXPECT_VALIDITY(*s.checker, cfg({3.5, 4.25 + kGap}), Validity::kValid);
  // Scaled by 2 along x the cube spans x in [3, 5].
  const Rig t = make(room({shelf_mesh(Vec3(3, 3, 0), Vec3(2, 1, 1))}), holonomic_box(0.5));
  EXPECT_VALIDITY(*t.checker, cfg({5.25 - kGap, 3.5}), Validity::kObstacle);
  EXPECT_VALIDITY(*t.checker, cfg({5.25 + kGap, 3.5}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({5.25 - kGap, 3.5}), Validity::kValid);  // unscaled: missed
}

// ------------------------------------------------------------ bounds

TEST(ValidityChecker, OutsideWorkspaceBounds) {
  const Rig s = make(room({}), holonomic_box(0.5));
  // x in C-space [0, 10], but the box reaches x - 0.25.
  EXPECT_VALIDITY(*s.checker, cfg({0.25 - kGap, 5}), Validity::kOutsideBounds);
  EXPECT_VALIDITY(*s.checker, cfg({0.25 + kGap, 5}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({5, 9.75 + kGap}), Validity::kOutsideBounds);
  EXPECT_VALIDITY(*s.checker, cfg({5, 9.75 - kGap}), Validity::kValid);
  // The robot frame itself outside the workspace: outside the C-space.
  EXPECT_VALIDITY(*s.checker, cfg({-0.5, 5}), Validity::kOutsideCspace);
  EXPECT_VALIDITY(*s.checker, cfg({5, 10.5}), Validity::kOutsideCspace);

  // Too tall for the room: the box spans z in [0, 0.5] under a 0.4 m ceiling.
  const Rig low = make(workspace(Vec3(0, 0, 0), Vec3(10, 10, 0.4), {}), holonomic_box(0.5));
  EXPECT_VALIDITY(*low.checker, cfg({5, 5}), Validity::kOutsideBounds);

  // A flying sphere of radius 0.3 sinking into the floor.
  const Rig fly = make(workspace(Vec3(0, 0, 0), Vec3(10, 10, 4), {}), flyer({sphere(0.3)}));
  EXPECT_VALIDITY(*fly.checker, cfg({5, 5, 0.3 - kGap, 0}), Validity::kOutsideBounds);
  EXPECT_VALIDITY(*fly.checker, cfg({5, 5, 0.3 + kGap, 0}), Validity::kValid);
  EXPECT_VALIDITY(*fly.checker, cfg({5, 5, 3.7 + kGap, 0}), Validity::kOutsideBounds);
}

TEST(ValidityChecker, RotatedBoxCornerLeavesBounds) {
  // Unit square at x = 9.4: its face is at 9.9 (inside x <= 10), its corner at yaw pi/4 at 10.107.
  const Rig s = make(room({}), planar_square());
  EXPECT_VALIDITY(*s.checker, cfg({9.4, 5, 0}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({9.4, 5, M_PI / 4}), Validity::kOutsideBounds);
  EXPECT_VALIDITY(*s.checker, cfg({9.4, 5, -3 * M_PI / 4}), Validity::kOutsideBounds);
  EXPECT_VALIDITY(*s.checker, cfg({9.4, 5, M_PI / 2}), Validity::kValid);
  // Against the lower y bound: centre at y = 0.6, corner at 0.6 - 0.7071 < 0.
  EXPECT_VALIDITY(*s.checker, cfg({5, 0.6, 0}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({5, 0.6, M_PI / 4}), Validity::kOutsideBounds);
  EXPECT_VALIDITY(*s.checker, cfg({5, 0.72, M_PI / 4}), Validity::kValid);
}

TEST(ValidityChecker, RobotRestingOnTheFloorIsInsideAtEveryYaw) {
  // The square spans z in [0, 0.5] exactly; the floor is z = 0. Touching a bound is inside.
  const Rig s = make(room({}), planar_square());
  for (int i = -50; i <= 50; ++i) {
    const double yaw = i * M_PI / 50;
    EXPECT_VALIDITY(*s.checker, cfg({5, 5, yaw}), Validity::kValid);
  }
}

// ------------------------------------------------------------ C-space, NaN, dimension

TEST(ValidityChecker, JointLimits) {
  // Limits: q0 in [-3, 3], q1 in [-1.5, 1.25]. Mounted high enough that the hanging link stays
  // above the floor.
  const Rig s = make(workspace(Vec3(0, 0, 0), Vec3(10, 10, 4), {}), crane(), at(Vec3(5, 5, 1.2)));
  EXPECT_VALIDITY(*s.checker, cfg({0, 0}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({3.0, 1.25}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({-3.0, -1.5}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({3.01, 0}), Validity::kOutsideCspace);
  EXPECT_VALIDITY(*s.checker, cfg({-3.01, 0}), Validity::kOutsideCspace);
  EXPECT_VALIDITY(*s.checker, cfg({0, 1.26}), Validity::kOutsideCspace);
  EXPECT_VALIDITY(*s.checker, cfg({0, -1.51}), Validity::kOutsideCspace);
  // The checker exposes the limits as its C-space bounds.
  EXPECT_EQ(s.checker->lower(), cfg({-3.0, -1.5}));
  EXPECT_EQ(s.checker->upper(), cfg({3.0, 1.25}));
}

TEST(ValidityChecker, YawIsNeverOutsideCspace) {
  // Any angle is a valid yaw: 4.0 rad is the same heading as 4.0 - 2 pi.
  const Rig s = make(room({}), planar_square());
  EXPECT_VALIDITY(*s.checker, cfg({5, 5, 4.0}), Validity::kValid);
  EXPECT_VALIDITY(*s.checker, cfg({5, 5, -10.0}), Validity::kValid);
  // ...but still placed by it: yaw pi/4 + 2 pi at x = 9.4 puts a corner outside.
  EXPECT_VALIDITY(*s.checker, cfg({9.4, 5, M_PI / 4 + 2 * M_PI}), Validity::kOutsideBounds);
}

TEST(ValidityChecker, NonFiniteConfigNeverReachesFcl) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // An obstacle everywhere the robot could be, so that reaching FCL would not report "valid"
  // either.
  const Rig h = make(room({box(10, 10, 2, Vec3(5, 5, 1))}), holonomic_box(0.5));
  Validity v = Validity::kValid;
  EXPECT_NO_THROW(v = h.checker->check(cfg({nan, 5})));
  EXPECT_EQ(v, Validity::kNonFinite);
  EXPECT_NO_THROW(v = h.checker->check(cfg({5, inf})));
  EXPECT_EQ(v, Validity::kNonFinite);
  EXPECT_NO_THROW(v = h.checker->check(cfg({-inf, 5})));
  EXPECT_EQ(v, Validity::kNonFinite);
  EXPECT_FALSE(h.checker->is_valid(cfg({nan, nan})));
  // Yaw is exempt from the C-space bounds, so a NaN yaw must be caught by the finiteness gate.
  const Rig p = make(room({}), planar_square());
  EXPECT_NO_THROW(v = p.checker->check(cfg({5, 5, nan})));
  EXPECT_EQ(v, Validity::kNonFinite);
  EXPECT_NO_THROW(v = p.checker->check(cfg({5, 5, inf})));
  EXPECT_EQ(v, Validity::kNonFinite);
  const Rig c = make(workspace(Vec3(0, 0, 0), Vec3(10, 10, 4), {}), crane(), at(Vec3(5, 5, 1.2)));
  EXPECT_NO_THROW(v = c.checker->check(cfg({0, nan})));
  EXPECT_EQ(v, Validity::kNonFinite);
}

TEST(ValidityChecker, WrongDimension) {
  const Rig h = make(room({}), holonomic_box(0.5));
  EXPECT_VALIDITY(*h.checker, cfg({5, 5, 0}), Validity::kWrongDimension);
  EXPECT_VALIDITY(*h.checker, cfg({5}), Validity::kWrongDimension);
  EXPECT_VALIDITY(*h.checker, Config(), Validity::kWrongDimension);
  const Rig p = make(room({}), planar_square());
  EXPECT_VALIDITY(*p.checker, cfg({5, 5}), Validity::kWrongDimension);
  const Rig c = make(workspace(Vec3(0, 0, 0), Vec3(10, 10, 4), {}), crane(), at(Vec3(5, 5, 1.2)));
  EXPECT_VALIDITY(*c.checker, cfg({0, 0, 0}), Validity::kWrongDimension);
}

// ------------------------------------------------------------ robot-robot

TEST(RobotsCollide, BoxesTouchingAndJustApart) {
  const auto model = holonomic_box(0.5);
  const MountedRobot a(model, Pose()), b(model, Pose());
  // Centres 0.5 apart touch; overlap by 1 mm, then 1 mm apart.
  EXPECT_TRUE(robots_collide(a, cfg({2, 2}), b, cfg({2.5 - kGap, 2})));
  EXPECT_FALSE(robots_collide(a, cfg({2, 2}), b, cfg({2.5 + kGap, 2})));
  EXPECT_TRUE(robots_collide(b, cfg({2.5 - kGap, 2}), a, cfg({2, 2})));
  EXPECT_FALSE(robots_collide(b, cfg({2.5 + kGap, 2}), a, cfg({2, 2})));
  EXPECT_TRUE(robots_collide(a, cfg({2, 2}), b, cfg({2 + 0.5 - kGap, 2 - 0.5 + kGap})));
  EXPECT_FALSE(robots_collide(a, cfg({2, 2}), b, cfg({2 + 0.5 - kGap, 2 - 0.5 - kGap})));
  EXPECT_TRUE(robots_collide(a, cfg({2, 2}), b, cfg({2, 2})));
}

TEST(RobotsCollide, RotatedSquareCornerTouchesNeighbour) {
  // Square (half-diagonal 0.7071) at (3, 5) and a 0.5 box whose face is at x - 0.25.
  const MountedRobot sq(planar_square(), Pose()), bx(holonomic_box(0.5), Pose());
  const double x = 3 + kHalfDiag + 0.25;
  EXPECT_TRUE(robots_collide(sq, cfg({3, 5, M_PI / 4}), bx, cfg({x - kGap, 5})));
  EXPECT_FALSE(robots_collide(sq, cfg({3, 5, M_PI / 4}), bx, cfg({x + kGap, 5})));
  EXPECT_FALSE(robots_collide(sq, cfg({3, 5, 0}), bx, cfg({x - kGap, 5})));
}

TEST(RobotsCollide, MountedCraneAgainstDrone) {
  // Crane base at (5, 5, 1.2): at q = 0 the boom spans x in [5, 7], y in [4.9, 5.1], z in
  // [1.6, 1.8].
  const MountedRobot c(crane(), at(Vec3(5, 5, 1.2)));
  const MountedRobot d(flyer({sphere(0.3)}), Pose());
  EXPECT_TRUE(robots_collide(c, cfg({0, 0}), d, cfg({6.5, 5, 2.1 - kGap, 0})));
  EXPECT_FALSE(robots_collide(c, cfg({0, 0}), d, cfg({6.5, 5, 2.1 + kGap, 0})));
  // Slewed to +y the boom is elsewhere.
  EXPECT_FALSE(robots_collide(c, cfg({M_PI / 2, 0}), d, cfg({6.5, 5, 2.1 - kGap, 0})));
  EXPECT_TRUE(robots_collide(d, cfg({5, 6.5, 2.1 - kGap, 0}), c, cfg({M_PI / 2, 0})));
}

TEST(RobotsCollide, ShapeRejectionsAgreeWithFclNarrowPhase) {
  // robots_collide rejects shape pairs by bounding spheres, enclosing
  // capsules and the separating axes of enclosing boxes before FCL's narrow phase: over
  // random boxes, cylinders and spheres in random orientations, most near
  // contact, its verdict must be FCL's own on the same shapes and transforms.
  // robots_may_touch must say yes to every collision, and to no pair farther
  // apart than 1e-5 m.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> size(0.05, 1.5), angle(-M_PI, M_PI), unit(0, 1);
  auto random_shape = [&] {
    const double pick = unit(rng);
    const Vec3 rpy(angle(rng), angle(rng), angle(rng));
    if (pick < 0.6) return box(size(rng), 0.2 * size(rng), 0.2 * size(rng), Vec3::Zero(), rpy);
    Shape s = pick < 0.85 ? test::cylinder(0.3 * size(rng), size(rng)) : sphere(0.5 * size(rng));
    s.pose.rpy = rpy;
    return s;
  };
  int hits = 0, misses = 0;
  for (int n = 0; n < 20000; ++n) {
    const MountedRobot a(flyer({random_shape()}), Pose()), b(flyer({random_shape()}), Pose());
    const double reach = a.radii()[0] + b.radii()[0];
    const Vec3 dir = Vec3(angle(rng), angle(rng), angle(rng)).normalized();
    const Vec3 offset = dir * reach * unit(rng);
    const Config qa = cfg({5, 5, 5, angle(rng)});
    const Config qb = cfg({5 + offset.x(), 5 + offset.y(), 5 + offset.z(), angle(rng)});
    const PlacedRobot pa = place(a, qa), pb = place(b, qb);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(a.geometries()[0].get(), to_fcl(pa.transforms[0]), b.geometries()[0].get(),
                 to_fcl(pb.transforms[0]), request, result);
    ASSERT_EQ(robots_collide(pa, pb), result.isCollision()) << "case " << n;
    // The counting test may only add pairs closer than a micrometre or so.
    const bool may = robots_may_touch(pa, pb);
    if (result.isCollision()) {
      ASSERT_TRUE(may) << "case " << n;
    } else if (may) {
      fcl::DistanceRequestd dreq;
      fcl::DistanceResultd dres;
      fcl::distance(a.geometries()[0].get(), to_fcl(pa.transforms[0]), b.geometries()[0].get(),
                    to_fcl(pb.transforms[0]), dreq, dres);
      ASSERT_LT(dres.min_distance, 1e-5) << "case " << n;
    }
    (result.isCollision() ? hits : misses)++;
  }
  // Both verdicts are common, so the comparison tests something either way.
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 2000);
}

// ------------------------------------------------------------ motion validation

TEST(MotionValidator, DefaultResolution) {
  // Robot 0.2 thin, obstacle 0.05 thin: a quarter of 0.05.
  {
    const Rig s = make(room({box(0.05, 4, 1, Vec3(4.6, 5, 0.5))}), holonomic_box(0.2));
    EXPECT_NEAR(default_motion_resolution(s.robot->model(), *s.world), 0.0125, 1e-12);
  }
  // No obstacles and a 0.5 box (0.5 thick in z too): a quarter is 0.125, capped at 0.05.
  {
    const Rig s = make(room({}), holonomic_box(0.5));
    EXPECT_NEAR(default_motion_resolution(s.robot->model(), *s.world), 0.05, 1e-12);
  }
  // A 0.08 m sphere robot among 1 m boxes: 0.02.
  {
    const Rig s = make(room({box(1, 1, 1, Vec3(5, 5, 0.5))}), flyer({sphere(0.04)}));
    EXPECT_NEAR(default_motion_resolution(s.robot->model(), *s.world), 0.02, 1e-12);
  }
  // A mesh flattened to 0.1 m: 0.025.
  {
    const Rig s = make(room({shelf_mesh(Vec3(3, 3, 0), Vec3(1, 1, 0.1))}), holonomic_box(0.5));
    EXPECT_NEAR(default_motion_resolution(s.robot->model(), *s.world), 0.025, 1e-12);
  }
}

TEST(MotionValidator, RejectsResolutionThatIsNotPositive) {
  const Rig s = make(room({}), holonomic_box(0.5));
  EXPECT_THROW(MotionValidator(s.checker, 0.0), std::invalid_argument);
  EXPECT_THROW(MotionValidator(s.checker, -0.1), std::invalid_argument);
  EXPECT_THROW(MotionValidator(s.checker, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_NO_THROW(MotionValidator(s.checker, 0.01));
}

TEST(MotionValidator, SegmentThroughThinWallIsRejected) {
  // Wall 5 cm thick at x in [4.575, 4.625], y in [3, 7]; robot 0.2 wide.
  const Rig s = make(room({box(0.05, 4, 1, Vec3(4.6, 5, 0.5))}), holonomic_box(0.2));
  const MotionValidator mv(s.checker, default_motion_resolution(s.robot->model(), *s.world));
  const Config a = cfg({4, 5}), b = cfg({6, 5});
  // The endpoints (robot at [3.9, 4.1] and [5.9, 6.1]) and the midpoint ([4.9, 5.1]) are all free:
  // the wall only shows between them.
  ASSERT_TRUE(s.checker->is_valid(a));
  ASSERT_TRUE(s.checker->is_valid(b));
  ASSERT_TRUE(s.checker->is_valid(cfg({5, 5})));
  EXPECT_FALSE(mv.check_motion(a, b));
  EXPECT_FALSE(mv.check_motion(b, a));
  // Past the end of the wall (robot y in [8.4, 8.6]) the same motion is free.
  EXPECT_TRUE(mv.check_motion(cfg({4, 8.5}), cfg({6, 8.5})));
  // Along the wall, never crossing it.
  EXPECT_TRUE(mv.check_motion(cfg({4, 3}), cfg({4, 7})));
}

TEST(MotionValidator, TimedSegmentsAreCheckedAtTenthsOfSteps) {
  // With a 5 m resolution the 2 m segment needs no intermediate check for the
  // resolution's sake, but a segment of 10 time steps is checked at 100 instants
  // (every 2 cm here), which cannot miss the 25 cm band where robot and wall overlap.
  const Rig s = make(room({box(0.05, 4, 1, Vec3(4.6, 5, 0.5))}), holonomic_box(0.2));
  const MotionValidator mv(s.checker, 5.0);
  EXPECT_FALSE(mv.check_motion(cfg({4, 5}), cfg({6, 5}), 10));
  EXPECT_TRUE(mv.check_motion(cfg({4, 8.5}), cfg({6, 8.5}), 10));
}

TEST(MotionValidator, RotationSweepsBoomThroughThinPost) {
  // A 2 m long, 0.1 m wide boom sticking out of a planar robot at (5, 5) along its x axis,
  // turning in place from yaw -0.3 to 0.5. A post of radius 2 cm at (6.9, 5) is hit only
  // while |yaw| < about 0.037 (1.9 sin(yaw) < 0.05 + 0.02); both endpoints and the midpoint
  // (yaw 0.1) are clear.
  auto boom = std::make_shared<const RobotModel>(
      "boom", RobotKind::kPlanar, std::vector<Shape>{box(2, 0.1, 0.5, Vec3(1, 0, 0.25))},
      std::vector<Joint>{}, cfg({1, 1, 1}));
  const Rig s = make(room({cylinder(0.02, 2, Vec3(6.9, 5, 1))}), boom);
  const MotionValidator mv(s.checker, default_motion_resolution(*boom, *s.world));
  EXPECT_NEAR(mv.resolution(), 0.01, 1e-12);  // a quarter of the post's 4 cm diameter
  const Config a = cfg({5, 5, -0.3}), b = cfg({5, 5, 0.5});
  ASSERT_TRUE(s.checker->is_valid(a));
  ASSERT_TRUE(s.checker->is_valid(b));
  ASSERT_TRUE(s.checker->is_valid(cfg({5, 5, 0.1})));
  ASSERT_FALSE(s.checker->is_valid(cfg({5, 5, 0.0})));
  EXPECT_FALSE(mv.check_motion(a, b));
  EXPECT_FALSE(mv.check_motion(b, a));
  // From yaw 2.9 to -2.9 the short turn passes through pi (boom pointing to -x, clear of the
  // post); the long way round would sweep through yaw 0 and hit it.
  ASSERT_TRUE(s.checker->is_valid(cfg({5, 5, M_PI})));
  EXPECT_TRUE(mv.check_motion(cfg({5, 5, 2.9}), cfg({5, 5, -2.9})));
  // From 1.2 to -1.2 the short turn passes through 0: hit.
  EXPECT_FALSE(mv.check_motion(cfg({5, 5, 1.2}), cfg({5, 5, -1.2})));
}

// ------------------------------------------------------------ clearance

TEST(ValidityChecker, ClearanceIsDistanceToNearestObstacle) {
  // Obstacle faces at x = 4.5 and y = 4.5; the 0.5 m robot's faces are 0.25 from its centre.
  const Rig s = make(room({box(1, 1, 1, Vec3(5, 5, 0.5))}), holonomic_box(0.5));
  EXPECT_NEAR(s.checker->clearance(cfg({3.75, 5})), 0.5, 1e-6);  // to the face at x = 4.5
  EXPECT_NEAR(s.checker->clearance(cfg({3.75, 3.75})), 0.5 * std::sqrt(2.0), 1e-6);  // corner
  // The bounds are no clearance (the robot stands on the floor): only obstacles count.
  EXPECT_NEAR(s.checker->clearance(cfg({0.25, 5})), 4.0, 1e-6);
  // Capped: nothing beyond `enough` is measured.
  EXPECT_DOUBLE_EQ(s.checker->clearance(cfg({3.75, 5}), 0.1), 0.1);
  // Touching or inside an obstacle, outside the bounds or the C-space: no clearance.
  EXPECT_EQ(s.checker->clearance(cfg({4.25 + kGap, 5})), 0.0);
  EXPECT_EQ(s.checker->clearance(cfg({5, 5})), 0.0);
  EXPECT_EQ(s.checker->clearance(cfg({0.2, 5})), 0.0);
  EXPECT_EQ(s.checker->clearance(cfg({-1, 5})), 0.0);
  EXPECT_EQ(s.checker->clearance(cfg({1, 2, 3})), 0.0);
  EXPECT_STREQ(to_string(s.checker->check_bounds(cfg({5, 5}))), "valid");
  EXPECT_STREQ(to_string(s.checker->check_bounds(cfg({0.2, 5}))), "outside_bounds");
  EXPECT_STREQ(to_string(s.checker->check_bounds(cfg({-1, 5}))), "outside_cspace");
  // Without obstacles there is nothing to measure.
  const Rig empty = make(room({}), holonomic_box(0.5));
  EXPECT_EQ(empty.checker->clearance(cfg({5, 3})), std::numeric_limits<double>::infinity());
  EXPECT_EQ(empty.checker->clearance(cfg({5, 3}), 2.0), 2.0);
}

TEST(ValidityChecker, ClearanceOfRotatedRobotAndChain) {
  // A unit square at (3, 5) before a face at x = 4; turned by pi/4 its corner reaches 3.7071.
  const Rig p = make(room({box(1, 4, 1, Vec3(4.5, 5, 0.5))}), planar_square());
  EXPECT_NEAR(p.checker->clearance(cfg({3, 5, 0})), 0.5, 1e-6);
  EXPECT_NEAR(p.checker->clearance(cfg({3, 5, M_PI / 4})), 1 - kHalfDiag, 1e-6);
  // The crane mounted at (5, 5, 1): the hanging link's face at x = 7.1, a wall's at 7.3.
  const Rig c = make(room({box(0.2, 10, 2, Vec3(7.4, 5, 1))}), crane(), at(Vec3(5, 5, 1)));
  EXPECT_NEAR(c.checker->clearance(cfg({0, 0})), 0.2, 1e-6);
  EXPECT_EQ(c.checker->clearance(cfg({0, 2.0})), 0.0);  // outside the joint limits
}

// ------------------------------------------------------------ threads

TEST(ValidityChecker, ConcurrentChecksMatchSingleThreaded) {
  const Rig s = make(room({box(1, 3, 1, Vec3(5, 5, 0.5)), cylinder(0.4, 2, Vec3(2, 7, 1)),
                           sphere(0.6, Vec3(8, 2, 0.3)), shelf_mesh(Vec3(7, 7, 0))}),
                     planar_square());
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> xy(-0.5, 10.5), yaw(-M_PI, M_PI);
  std::vector<Config> qs;
  for (int i = 0; i < 1500; ++i) qs.push_back(cfg({xy(rng), xy(rng), yaw(rng)}));
  std::vector<Validity> expected;
  for (const Config& q : qs) expected.push_back(s.checker->check(q));
  // The sample must exercise more than one outcome for the comparison to mean anything.
  int valid = 0, obstacle = 0, bounds = 0;
  for (Validity v : expected) {
    valid += v == Validity::kValid;
    obstacle += v == Validity::kObstacle;
    bounds += v == Validity::kOutsideBounds || v == Validity::kOutsideCspace;
  }
  EXPECT_GT(valid, 100);
  EXPECT_GT(obstacle, 100);
  EXPECT_GT(bounds, 100);

  constexpr int kThreads = 4;
  std::vector<std::vector<Validity>> results(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      // Each thread walks the list twice from a different offset, so that a
      // configuration is sometimes checked by several threads at once.
      auto& out = results[static_cast<size_t>(t)];
      out.assign(qs.size(), Validity::kValid);
      for (size_t k = 0; k < 2 * qs.size(); ++k) {
        const size_t i = (k + static_cast<size_t>(t) * 97) % qs.size();
        out[i] = s.checker->check(qs[i]);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    for (size_t i = 0; i < qs.size(); ++i) {
      ASSERT_EQ(results[static_cast<size_t>(t)][i], expected[i])
          << "thread " << t << " config " << qs[i].transpose();
    }
  }
}

}  // namespace
}  // namespace mrmp
