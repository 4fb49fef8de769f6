// Unit tests of mrmp::RobotModel: forward kinematics of every kind, C-space
// metric (difference, interpolation, motion time), the displacement bound and
// C-space bounds. Every expected value below is worked out by hand in the comments.
#include "mrmp/core/robot_model.h"

#include <gtest/gtest.h>
#include <rapidcheck.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "test_util.h"

namespace mrmp {
namespace {

constexpr double kTol = 1e-9;

using test::box;

using test::sphere;

using test::cfg;

Eigen::VectorXd vel(std::initializer_list<double> v) {
  return cfg(v);
}

void expect_vec_near(const Vec3& actual, const Vec3& expected, double tol = kTol) {
  EXPECT_NEAR(actual.x(), expected.x(), tol)
      << "actual " << actual.transpose() << " expected " << expected.transpose();
  EXPECT_NEAR(actual.y(), expected.y(), tol)
      << "actual " << actual.transpose() << " expected " << expected.transpose();
  EXPECT_NEAR(actual.z(), expected.z(), tol)
      << "actual " << actual.transpose() << " expected " << expected.transpose();
}

void expect_config_near(const Config& actual, const Config& expected, double tol = kTol) {
  ASSERT_EQ(actual.size(), expected.size());
  for (Eigen::Index i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], tol) << "index " << i << ": actual " << actual.transpose()
                                             << " expected " << expected.transpose();
  }
}

// The crane of docs/formats.md: a z-axis joint carrying a 2 m boom, then a y-axis
// joint at the boom's end carrying a 1 m hanging link.
std::vector<Joint> crane_joints() {
  Joint j0;
  j0.name = "slew";
  j0.origin.xyz = Vec3(0, 0, 0.5);
  j0.axis = Vec3::UnitZ();
  j0.lower = -3.0;
  j0.upper = 3.0;
  j0.max_velocity = 1.0;
  j0.link = {box(2.0, 0.2, 0.2, Vec3(1.0, 0, 0))};
  Joint j1;
  j1.name = "luff";
  j1.origin.xyz = Vec3(2.0, 0, 0);
  j1.axis = Vec3::UnitY();
  j1.lower = -1.5;
  j1.upper = 1.25;
  j1.max_velocity = 0.5;
  j1.link = {box(0.2, 0.2, 1.0, Vec3(0, 0, -0.5))};
  return {j0, j1};
}

RobotModel crane(std::vector<Shape> base_geometry = {}) {
  return RobotModel("crane", RobotKind::kSerialChain, std::move(base_geometry), crane_joints(),
                    vel({1.0, 0.5}));
}

// ---------------------------------------------------------------- kinematics

TEST(RobotModelKinematics, Holonomic2dTranslatesShapes) {
  RobotModel m("shuttle", RobotKind::kHolonomic2d, {box(0.5, 0.5, 0.5, Vec3(0.1, 0.2, 0.25))}, {},
               vel({1, 1}));
  EXPECT_EQ(m.dof(), 2);
  EXPECT_TRUE(m.is_mobile());
  EXPECT_FALSE(m.is_wrapped(0));
  EXPECT_FALSE(m.is_wrapped(1));
  std::vector<Transform> t;
  m.shape_transforms(cfg({3, 4}), Transform::Identity(), &t);
  ASSERT_EQ(t.size(), 1u);
  // (3, 4, 0) + (0.1, 0.2, 0.25)
  expect_vec_near(t[0].translation(), Vec3(3.1, 4.2, 0.25));
  EXPECT_TRUE(t[0].linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(RobotModelKinematics, PlanarRotatesShapeOffsetsByYaw) {
  // Shape 0 sits 1 m ahead of the robot frame; shape 1 at the origin, itself yawed by pi/2.
  RobotModel m("agv", RobotKind::kPlanar,
               {box(0.2, 0.2, 0.2, Vec3(1.0, 0, 0.3)),
                box(0.4, 0.2, 0.2, Vec3(0, 0, 0.1), Vec3(0, 0, M_PI / 2))},
               {}, vel({1, 1, 1}));
  EXPECT_EQ(m.dof(), 3);
  EXPECT_TRUE(m.is_wrapped(2));
  EXPECT_FALSE(m.is_wrapped(0));
  std::vector<Transform> t;
  m.shape_transforms(cfg({2, 3, M_PI / 2}), Transform::Identity(), &t);
  ASSERT_EQ(t.size(), 2u);
  // (2, 3) + Rz(pi/2) * (1, 0) = (2, 4); z unchanged.
  expect_vec_near(t[0].translation(), Vec3(2, 4, 0.3));
  // The robot's x axis points along world +y.
  expect_vec_near(t[0].linear().col(0), Vec3(0, 1, 0));
  expect_vec_near(t[1].translation(), Vec3(2, 3, 0.1));
  // Yaw pi/2 of the robot plus pi/2 of the shape: the shape's x axis points along world -x.
  expect_vec_near(t[1].linear().col(0), Vec3(-1, 0, 0));
  expect_vec_near(t[1].linear().col(1), Vec3(0, -1, 0));

  // Yaw pi/6: offset (1, 0) becomes (cos 30deg, sin 30deg) = (0.8660254, 0.5).
  m.shape_transforms(cfg({0, 0, M_PI / 6}), Transform::Identity(), &t);
  expect_vec_near(t[0].translation(), Vec3(std::sqrt(3.0) / 2, 0.5, 0.3));
}

TEST(RobotModelKinematics, FreeFlyerUsesZAndYaw) {
  RobotModel m("drone", RobotKind::kFreeFlyer,
               {sphere(0.3, Vec3(0.5, 0, 0)), sphere(0.1, Vec3(0, 0.25, -0.2))}, {},
               vel({2, 2, 1, 3}));
  EXPECT_EQ(m.dof(), 4);
  EXPECT_TRUE(m.is_wrapped(3));
  EXPECT_FALSE(m.is_wrapped(2));
  std::vector<Transform> t;
  m.shape_transforms(cfg({1, 2, 3, M_PI}), Transform::Identity(), &t);
  ASSERT_EQ(t.size(), 2u);
  // Yaw pi flips x and y offsets: (1, 2, 3) + (-0.5, 0, 0) and (1, 2, 3) + (0, -0.25, -0.2).
  expect_vec_near(t[0].translation(), Vec3(0.5, 2, 3));
  expect_vec_near(t[1].translation(), Vec3(1, 1.75, 2.8));
  // Yaw -pi/2: (x, y) -> (y, -x).
  m.shape_transforms(cfg({0, 0, 1, -M_PI / 2}), Transform::Identity(), &t);
  expect_vec_near(t[0].translation(), Vec3(0, -0.5, 1));
  expect_vec_near(t[1].translation(), Vec3(0.25, 0, 0.8));
}

TEST(RobotModelKinematics, SerialChainWithYAxisJoint) {
  RobotModel m = crane();
  EXPECT_FALSE(m.is_mobile());
  EXPECT_EQ(m.dof(), 2);
  EXPECT_FALSE(m.is_wrapped(0));
  EXPECT_FALSE(m.is_wrapped(1));
  ASSERT_EQ(m.shapes().size(), 2u);
  EXPECT_EQ(m.shapes()[0].frame, 0);
  EXPECT_EQ(m.shapes()[1].frame, 1);
  std::vector<Transform> t;

  // q = 0: boom centre (1, 0, 0.5); hanging link centre (2, 0, 0.5) + (0, 0, -0.5).
  m.shape_transforms(cfg({0, 0}), Transform::Identity(), &t);
  ASSERT_EQ(t.size(), 2u);
  expect_vec_near(t[0].translation(), Vec3(1, 0, 0.5));
  expect_vec_near(t[1].translation(), Vec3(2, 0, 0));

  // q = (0, pi/4): Ry(pi/4) * (0, 0, -0.5) = (-0.5 sin45, 0, -0.5 cos45).
  m.shape_transforms(cfg({0, M_PI / 4}), Transform::Identity(), &t);
  const double h = 0.5 * std::sqrt(0.5);
  expect_vec_near(t[0].translation(), Vec3(1, 0, 0.5));
  expect_vec_near(t[1].translation(), Vec3(2 - h, 0, 0.5 - h));

  // q = (pi/2, pi/2): boom along +y, centre (0, 1, 0.5); joint 1 at (0, 2, 0.5);
  // Ry(pi/2) * (0, 0, -0.5) = (-0.5, 0, 0), then Rz(pi/2) gives (0, -0.5, 0).
  m.shape_transforms(cfg({M_PI / 2, M_PI / 2}), Transform::Identity(), &t);
  expect_vec_near(t[0].translation(), Vec3(0, 1, 0.5));
  expect_vec_near(t[1].translation(), Vec3(0, 1.5, 0.5));
  // The hanging link's long (z) axis: Rz(pi/2) Ry(pi/2) e_z = Rz(pi/2) e_x = e_y.
  expect_vec_near(t[1].linear().col(2), Vec3(0, 1, 0));
}

TEST(RobotModelKinematics, SerialChainMountedOnYawedBase) {
  // A fixed base shape plus the crane, mounted at (10, 6, 0) turned by pi/2.
  RobotModel m = crane({box(0.4, 0.4, 0.4, Vec3(0, 0, 0.2))});
  ASSERT_EQ(m.shapes().size(), 3u);
  EXPECT_EQ(m.shapes()[0].frame, -1);
  Pose base;
  base.xyz = Vec3(10, 6, 0);
  base.rpy = Vec3(0, 0, M_PI / 2);
  std::vector<Transform> t;
  m.shape_transforms(cfg({0, 0}), base.transform(), &t);
  ASSERT_EQ(t.size(), 3u);
  // Base shape: (10, 6, 0) + Rz(pi/2)(0, 0, 0.2).
  expect_vec_near(t[0].translation(), Vec3(10, 6, 0.2));
  // Boom: (10, 6, 0) + Rz(pi/2)(1, 0, 0.5) = (10, 7, 0.5).
  expect_vec_near(t[1].translation(), Vec3(10, 7, 0.5));
  // Hanging link: (10, 6, 0) + Rz(pi/2)(2, 0, 0) = (10, 8, 0).
  expect_vec_near(t[2].translation(), Vec3(10, 8, 0));

  // Slew by -pi/2 cancels the base yaw: boom along world +x again.
  m.shape_transforms(cfg({-M_PI / 2, 0}), base.transform(), &t);
  expect_vec_near(t[0].translation(), Vec3(10, 6, 0.2));
  expect_vec_near(t[1].translation(), Vec3(11, 6, 0.5));
  expect_vec_near(t[2].translation(), Vec3(12, 6, 0));
}

TEST(RobotModelKinematics, PoseTransformIsYawPitchRoll) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): with roll = pi/2 and yaw = pi/2, e_y -> Rx: e_z -> Rz: e_z;
  // e_x -> Rx: e_x -> Rz: e_y.
  Pose p;
  p.xyz = Vec3(1, 2, 3);
  p.rpy = Vec3(M_PI / 2, 0, M_PI / 2);
  const Transform t = p.transform();
  expect_vec_near(t.translation(), Vec3(1, 2, 3));
  expect_vec_near(t.linear() * Vec3::UnitX(), Vec3(0, 1, 0));
  expect_vec_near(t.linear() * Vec3::UnitY(), Vec3(0, 0, 1));
  expect_vec_near(t.linear() * Vec3::UnitZ(), Vec3(1, 0, 0));
}

// ------------------------------------------------------------ C-space metric

TEST(RobotModelMetric, MotionTimeIsMaxOverDimensions) {
  RobotModel h("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, vel({1, 2}));
  // |3|/1 = 3 and |4|/2 = 2: the x axis dominates.
  EXPECT_NEAR(h.motion_time(cfg({0, 0}), cfg({3, 4})), 3.0, kTol);
  // |-1|/1 = 1, |-5|/2 = 2.5.
  EXPECT_NEAR(h.motion_time(cfg({1, 1}), cfg({0, -4})), 2.5, kTol);
  EXPECT_NEAR(h.motion_time(cfg({1, 1}), cfg({1, 1})), 0.0, kTol);

  RobotModel c = crane();
  // Joints are not wrapped: 3 -> -3 is a 6 rad turn at 1 rad/s; 0.5 rad at 0.5 rad/s is 1 s.
  EXPECT_NEAR(c.motion_time(cfg({3.0, 0}), cfg({-3.0, 0.5})), 6.0, kTol);
  EXPECT_NEAR(c.motion_time(cfg({0, 0}), cfg({0.5, -1.0})), 2.0, kTol);
}

TEST(RobotModelMetric, MotionTimeWrapsYaw) {
  RobotModel p("p", RobotKind::kPlanar, {box(1, 1, 1)}, {}, vel({1, 2, 0.5}));
  // Yaw 3.0 -> -3.0 is a turn of 2 pi - 6 = 0.2831853 rad, not 6 rad: 0.2832 / 0.5 = 0.5663706 s.
  const double turn = 2 * M_PI - 6.0;
  EXPECT_NEAR(turn, 0.2831853, 1e-7);
  EXPECT_NEAR(p.motion_time(cfg({0, 0, 3.0}), cfg({0.1, 0.2, -3.0})), turn / 0.5, kTol);
  EXPECT_NEAR(p.motion_time(cfg({0, 0, -3.0}), cfg({0, 0, 3.0})), turn / 0.5, kTol);
  // Translation dominating: 2 / 1 = 2 s against a 0.1 rad / 0.5 = 0.2 s turn.
  EXPECT_NEAR(p.motion_time(cfg({0, 0, 0.05}), cfg({2, 0, -0.05})), 2.0, kTol);

  RobotModel f("f", RobotKind::kFreeFlyer, {sphere(0.3)}, {}, vel({2, 2, 1, 3}));
  // z: 1.5 / 1 = 1.5 s; yaw 3.0 -> -3.0: 0.2832 / 3 = 0.094 s.
  EXPECT_NEAR(f.motion_time(cfg({0, 0, 0, 3.0}), cfg({0, 0, 1.5, -3.0})), 1.5, kTol);
  // yaw alone: 0.2832 / 3.
  EXPECT_NEAR(f.motion_time(cfg({1, 1, 1, 3.0}), cfg({1, 1, 1, -3.0})), turn / 3.0, kTol);
}

TEST(RobotModelMetric, DifferenceTakesShortestYawTurn) {
  RobotModel p("p", RobotKind::kPlanar, {box(1, 1, 1)}, {}, vel({1, 1, 1}));
  const double turn = 2 * M_PI - 6.0;
  expect_config_near(p.difference(cfg({0, 0, 3.0}), cfg({1, -1, -3.0})), cfg({1, -1, turn}));
  expect_config_near(p.difference(cfg({0, 0, -3.0}), cfg({0, 0, 3.0})), cfg({0, 0, -turn}));
  expect_config_near(p.difference(cfg({5, 5, 0.1}), cfg({4, 7, -0.1})), cfg({-1, 2, -0.2}));
  // Unwrapped joints keep the long way round.
  RobotModel c = crane();
  expect_config_near(c.difference(cfg({3.0, 0.1}), cfg({-3.0, -0.1})), cfg({-6.0, -0.2}));
}

TEST(RobotModelMetric, InterpolateTakesShortestYawTurn) {
  RobotModel p("p", RobotKind::kPlanar, {box(1, 1, 1)}, {}, vel({1, 1, 1}));
  const Config a = cfg({0, 0, 3.0});
  const Config b = cfg({4, -2, -3.0});
  const double turn = 2 * M_PI - 6.0;  // 0.2832, counter-clockwise through pi
  // s = 0.25: yaw 3 + 0.0708 = 3.0708, still below pi.
  expect_config_near(p.interpolate(a, b, 0.25), cfg({1, -0.5, 3.0 + 0.25 * turn}));
  // s = 0.75: yaw 3 + 0.2124 = 3.2124 > pi, wrapped to 3.2124 - 2 pi = -3.0708.
  expect_config_near(p.interpolate(a, b, 0.75), cfg({3, -1.5, 3.0 + 0.75 * turn - 2 * M_PI}));
  // Every intermediate yaw stays within 0.1416 rad of pi, never passes through 0.
  for (int i = 0; i <= 20; ++i) {
    const Config q = p.interpolate(a, b, i / 20.0);
    EXPECT_LE(std::abs(wrap_angle(q[2] - M_PI)), M_PI - 3.0 + 1e-9) << "s = " << i / 20.0;
  }
  expect_config_near(p.interpolate(a, b, 0.0), a);
  expect_config_near(p.interpolate(a, b, 1.0), b);

  // Serial chains interpolate joints linearly, the long way round.
  RobotModel c = crane();
  expect_config_near(c.interpolate(cfg({3.0, 0}), cfg({-3.0, 1.0}), 0.5), cfg({0.0, 0.5}));
}

TEST(RobotModelMetric, NormalizeWrapsOnlyYaw) {
  RobotModel f("f", RobotKind::kFreeFlyer, {sphere(0.3)}, {}, vel({1, 1, 1, 1}));
  // x, y, z untouched even when large; yaw 4.0 -> 4.0 - 2 pi = -2.2832.
  expect_config_near(f.normalize(cfg({7, -8, 9, 4.0})), cfg({7, -8, 9, 4.0 - 2 * M_PI}));
  expect_config_near(f.normalize(cfg({0, 0, 0, -7.0})), cfg({0, 0, 0, -7.0 + 2 * M_PI}));
}

// ------------------------------------------------------------ construction

TEST(RobotModelConstruction, ThrowsOnWrongVelocityCount) {
  EXPECT_THROW(RobotModel("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, vel({1, 1, 1})),
               std::invalid_argument);
  EXPECT_THROW(RobotModel("p", RobotKind::kPlanar, {box(1, 1, 1)}, {}, vel({1, 1})),
               std::invalid_argument);
  EXPECT_THROW(RobotModel("f", RobotKind::kFreeFlyer, {sphere(1)}, {}, vel({1, 1, 1})),
               std::invalid_argument);
  EXPECT_THROW(RobotModel("c", RobotKind::kSerialChain, {}, crane_joints(), vel({1})),
               std::invalid_argument);
  EXPECT_THROW(RobotModel("c", RobotKind::kSerialChain, {}, crane_joints(), vel({1, 1, 1})),
               std::invalid_argument);
  EXPECT_NO_THROW(RobotModel("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, vel({1, 1})));
  EXPECT_NO_THROW(RobotModel("c", RobotKind::kSerialChain, {}, crane_joints(), vel({1, 1})));
}

TEST(RobotModelConstruction, ThrowsOnNonPositiveVelocity) {
  EXPECT_THROW(RobotModel("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, vel({1, 0})),
               std::invalid_argument);
  EXPECT_THROW(RobotModel("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, vel({-1, 1})),
               std::invalid_argument);
  EXPECT_THROW(RobotModel("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, vel({1, std::nan("")})),
               std::invalid_argument);
}

// ------------------------------------------------------------ C-space bounds

TEST(RobotModelBounds, CspaceBoundsPerKind) {
  const Aabb ws{Vec3(-1, 2, 0.5), Vec3(10, 12, 4)};
  Config lo, hi;

  RobotModel h("h", RobotKind::kHolonomic2d, {box(1, 1, 1)}, {}, vel({1, 1}));
  h.cspace_bounds(ws, &lo, &hi);
  expect_config_near(lo, cfg({-1, 2}));
  expect_config_near(hi, cfg({10, 12}));

  RobotModel p("p", RobotKind::kPlanar, {box(1, 1, 1)}, {}, vel({1, 1, 1}));
  p.cspace_bounds(ws, &lo, &hi);
  expect_config_near(lo, cfg({-1, 2, -M_PI}));
  expect_config_near(hi, cfg({10, 12, M_PI}));

  RobotModel f("f", RobotKind::kFreeFlyer, {sphere(0.3)}, {}, vel({1, 1, 1, 1}));
  f.cspace_bounds(ws, &lo, &hi);
  expect_config_near(lo, cfg({-1, 2, 0.5, -M_PI}));
  expect_config_near(hi, cfg({10, 12, 4, M_PI}));

  RobotModel c = crane();
  c.cspace_bounds(ws, &lo, &hi);  // the workspace does not matter
  expect_config_near(lo, cfg({-3.0, -1.5}));
  expect_config_near(hi, cfg({3.0, 1.25}));
}

TEST(RobotModelBounds, MinExtentIsThinnestShape) {
  // Box 0.5 x 0.3 x 0.8 -> 0.3; sphere radius 0.1 -> diameter 0.2.
  RobotModel f("f", RobotKind::kFreeFlyer, {sphere(0.1, Vec3(1, 0, 0)), sphere(0.4)}, {},
               vel({1, 1, 1, 1}));
  EXPECT_NEAR(f.min_extent(), 0.2, kTol);
  RobotModel p("p", RobotKind::kPlanar, {box(0.5, 0.3, 0.8)}, {}, vel({1, 1, 1}));
  EXPECT_NEAR(p.min_extent(), 0.3, kTol);
}

// ------------------------------------------------------- displacement bound

TEST(RobotModelDisplacement, HandComputedCases) {
  RobotModel h("h", RobotKind::kHolonomic2d, {box(0.5, 0.5, 0.5)}, {}, vel({1, 1}));
  // Pure translation by (3, 4): every point moves exactly 5 m.
  EXPECT_GE(h.max_displacement(cfg({0, 0}), cfg({3, 4})), 5.0 - kTol);
  // A point 1 m from the yaw axis turning by pi/2 moves a chord of sqrt(2) (arc pi/2).
  RobotModel p("p", RobotKind::kPlanar, {box(0.01, 0.01, 0.01, Vec3(1, 0, 0))}, {}, vel({1, 1, 1}));
  EXPECT_GE(p.max_displacement(cfg({0, 0, 0}), cfg({0, 0, M_PI / 2})), std::sqrt(2.0));
  // Yaw 3.0 -> -3.0 turns only 0.2832 rad, so the bound must not be the 6 rad one
  // (about 6 m for a point 1 m out): the true arc is 1.0087 * 0.2832 = 0.286 m.
  EXPECT_LT(p.max_displacement(cfg({0, 0, 3.0}), cfg({0, 0, -3.0})), 0.5);
  // The hanging link's far corners are at (2.1, +-0.1) from the slew axis; slewing
  // by 0.1 rad moves them a chord of 2 r sin(0.05) with r = hypot(2.1, 0.1).
  RobotModel c = crane();
  EXPECT_GE(c.max_displacement(cfg({0, 0}), cfg({0.1, 0})),
            2 * std::hypot(2.1, 0.1) * std::sin(0.05));
}

// World positions of a shape's reference points: its centre and, for boxes, its 8 corners.
std::vector<Vec3> probe_points(const Shape& s, const Transform& world) {
  std::vector<Vec3> pts{world.translation()};
  if (s.kind == ShapeKind::kBox) {
    const Vec3 h = 0.5 * s.size;
    for (int cx = -1; cx <= 1; cx += 2) {
      for (int cy = -1; cy <= 1; cy += 2) {
        for (int cz = -1; cz <= 1; cz += 2)
          pts.push_back(world * Vec3(cx * h.x(), cy * h.y(), cz * h.z()));
      }
    }
  }
  return pts;
}

double rc_uniform(double lo, double hi) {
  const int k = *rc::gen::inRange(0, 1000001);
  return lo + (hi - lo) * (k / 1000000.0);
}

// For random straight segments, no shape centre (nor box corner) is ever further
// than max_displacement(a, b) from where it started, at any point along the segment.
void check_displacement_bound(const RobotModel& m, const Transform& base, const Config& lo,
                              const Config& hi) {
  Config a(m.dof()), b(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    a[i] = rc_uniform(lo[i], hi[i]);
    b[i] = rc_uniform(lo[i], hi[i]);
  }
  const double bound = m.max_displacement(a, b);
  RC_ASSERT(bound >= 0.0);
  std::vector<Transform> ta, ts;
  m.shape_transforms(a, base, &ta);
  for (int k = 1; k <= 16; ++k) {
    const Config q = m.interpolate(a, b, k / 16.0);
    m.shape_transforms(q, base, &ts);
    for (size_t i = 0; i < ts.size(); ++i) {
      const auto pa = probe_points(m.shapes()[i].shape, ta[i]);
      const auto ps = probe_points(m.shapes()[i].shape, ts[i]);
      for (size_t j = 0; j < pa.size(); ++j) {
        const double moved = (ps[j] - pa[j]).norm();
        RC_ASSERT(moved <= bound + 1e-9);
      }
    }
  }
}

TEST(RobotModelDisplacement, BoundHoldsForRandomSegments) {
  const Aabb ws{Vec3(0, 0, 0), Vec3(10, 10, 3)};
  RobotModel h("h", RobotKind::kHolonomic2d, {box(0.5, 0.3, 0.5, Vec3(0.2, 0.1, 0.25))}, {},
               vel({1, 2}));
  RobotModel p("p", RobotKind::kPlanar,
               {box(0.8, 0.5, 0.4, Vec3(0.3, -0.1, 0.2), Vec3(0, 0, 0.4)),
                sphere(0.2, Vec3(-0.6, 0.2, 0.5))},
               {}, vel({1, 1, 1.5}));
  RobotModel f("f", RobotKind::kFreeFlyer, {sphere(0.3), box(1.0, 0.1, 0.1, Vec3(0.7, 0.3, -0.2))},
               {}, vel({2, 2, 1, 3}));
  RobotModel c = crane({box(0.4, 0.4, 0.4, Vec3(0, 0, 0.2))});
  Pose base;
  base.xyz = Vec3(5, 4, 0);
  base.rpy = Vec3(0.1, -0.2, 1.0);

  for (const RobotModel* m : {&h, &p, &f}) {
    Config lo, hi;
    m->cspace_bounds(ws, &lo, &hi);
    EXPECT_TRUE(rc::check(std::string("displacement bound, ") + to_string(m->kind()),
                          [&] { check_displacement_bound(*m, Transform::Identity(), lo, hi); }));
  }
  Config lo, hi;
  c.cspace_bounds(ws, &lo, &hi);
  EXPECT_TRUE(rc::check("displacement bound, serial_chain",
                        [&] { check_displacement_bound(c, base.transform(), lo, hi); }));
}

}  // namespace
}  // namespace mrmp
