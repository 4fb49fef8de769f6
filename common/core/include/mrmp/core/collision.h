// Collision checking with FCL: static obstacles in a broadphase manager, a
// thread-safe validity checker per mounted robot, and a motion validator.
#pragma once

#include <fcl/fcl.h>

#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "mrmp/core/robot_model.h"
#include "mrmp/core/scenario.h"

namespace mrmp {

using FclGeometry = std::shared_ptr<fcl::CollisionGeometryd>;

// FCL geometry of a shape (box, sphere, cylinder, or a mesh as an OBBRSS BVH).
FclGeometry make_fcl_geometry(const Shape& shape);

// Eigen isometry to FCL transform, after the finiteness gate.
fcl::Transform3d to_fcl(const Transform& t);

// The static obstacles of a workspace. Immutable after construction; queries are thread-safe.
class CollisionWorld {
 public:
  explicit CollisionWorld(const Workspace& workspace);
  // The same, checking `stop` every few thousand obstacles: when it says
  // stop, the world is left incomplete (complete() false, and unusable).
  // With a `deadline`, the broadphase's bulk build (not interruptible, and
  // measured to take about as long as making the obstacles' FCL objects) is
  // not started when it would end past the deadline by that estimate: the
  // world is left incomplete instead.
  CollisionWorld(const Workspace& workspace, const std::function<bool()>& stop,
                 std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt);
  // False when construction was stopped before every obstacle was in.
  bool complete() const { return complete_; }
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  const Workspace& workspace() const { return workspace_; }
  // True if `object` (already placed) touches any obstacle. `object` is not
  // modified, but FCL's API wants it non-const.
  bool collides(fcl::CollisionObjectd* object) const;
  // Distance from `object` (already placed, its AABB computed) to the nearest
  // obstacle, up to FCL's distance tolerance: 0 if they touch. Obstacles
  // `enough` or farther away are not measured: min(distance, enough).
  double distance(fcl::CollisionObjectd* object,
                  double enough = std::numeric_limits<double>::infinity()) const;
  // Smallest extent of any obstacle (infinity without obstacles).
  double min_obstacle_extent() const;

 private:
  Workspace workspace_;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects_;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> manager_;
  bool complete_ = true;
};

// Why a configuration is invalid.
enum class Validity {
  kValid,
  kNonFinite,
  kWrongDimension,
  kOutsideCspace,
  kOutsideBounds,
  kObstacle
};
const char* to_string(Validity v);

// A robot model at a mounting, with its FCL geometries.
class MountedRobot {
 public:
  MountedRobot(std::shared_ptr<const RobotModel> model, const Pose& base);

  const RobotModel& model() const { return *model_; }
  const std::shared_ptr<const RobotModel>& model_ptr() const { return model_; }
  const Pose& base_pose() const { return base_pose_; }
  const Transform& base() const { return base_; }
  const std::vector<FclGeometry>& geometries() const { return geometries_; }
  void transforms(const Config& q, std::vector<Transform>* out) const {
    model_->shape_transforms(q, base_, out);
  }

  // A capsule that encloses a shape, in the shape's frame: the points within
  // `radius` of the segment from -half to +half along axis `axis` (half = 0:
  // a sphere about the origin). For rejecting shape pairs before FCL's narrow
  // phase, which stays the only test that reports a collision.
  struct Capsule {
    int axis = 0;
    double half = 0.0;
    double radius = 0.0;
  };
  const std::vector<Capsule>& capsules() const { return capsules_; }
  // Shape::bounding_radius of every shape, computed once.
  const std::vector<double>& radii() const { return radii_; }
  // Half extents of a box about each shape's origin, in its frame, that
  // encloses it: a box's own, a cylinder's (r, r, length / 2), else the
  // cube around the bounding sphere.
  const std::vector<Vec3>& box_halves() const { return box_halves_; }

 private:
  std::shared_ptr<const RobotModel> model_;
  Pose base_pose_;
  Transform base_;
  std::vector<FclGeometry> geometries_;
  std::vector<Capsule> capsules_;
  std::vector<double> radii_;
  std::vector<Vec3> box_halves_;
};

// Exact world bounds of the whole robot at q (the union of its shapes' world
// AABBs); `tf` is scratch space for the shape transforms.
Aabb robot_aabb(const MountedRobot& robot, const Config& q, std::vector<Transform>* tf);

// True if robot a at qa touches robot b at qb. Both configurations must be finite.
bool robots_collide(const MountedRobot& a, const Config& qa, const MountedRobot& b,
                    const Config& qb);

// One robot at one configuration, its shapes placed once: for checking many
// configurations of another robot against it (constraints in the planners).
struct PlacedRobot {
  const MountedRobot* robot = nullptr;
  std::vector<Transform> transforms;
};
PlacedRobot place(const MountedRobot& robot, const Config& q);
bool robots_collide(const MountedRobot& a, const Config& qa, const PlacedRobot& b);
bool robots_collide(const PlacedRobot& a, const PlacedRobot& b);
// robots_collide, except that two boxes FCL's separating-axis test (of its
// OBB bounding volumes) does not find apart count as touching: they overlap,
// or are within about 1e-6 m. Faster than FCL's box-box contact test; for
// counting conflicts in the focal low level, not for validity.
bool robots_may_touch(const PlacedRobot& a, const PlacedRobot& b);
// Whether some shape of `a`, each moved by up to `grow`, may reach a shape of
// `b`: their bounding spheres meet. False proves the two cannot touch.
bool spheres_near(const PlacedRobot& a, const PlacedRobot& b, double grow);

// Validity of single configurations of one mounted robot: finiteness, C-space
// bounds (joint limits), workspace bounds and obstacles. Thread-safe.
class ValidityChecker {
 public:
  ValidityChecker(std::shared_ptr<const CollisionWorld> world,
                  std::shared_ptr<const MountedRobot> robot);

  Validity check(const Config& q) const;
  bool is_valid(const Config& q) const { return check(q) == Validity::kValid; }
  // check(q) without the obstacles: dimension, finiteness, C-space and
  // workspace bounds. A fraction of the cost of check(q).
  Validity check_bounds(const Config& q) const;
  // How far (m) every point of the robot at q may move, anyhow, before one of
  // its shapes could touch an obstacle: the smallest distance from any shape to
  // any obstacle, capped at `enough` (nothing farther is measured). 0 unless
  // check_bounds(q) is kValid, and 0 if a shape touches an obstacle. The
  // workspace bounds are not a distance here: check them with check_bounds.
  double clearance(const Config& q, double enough = std::numeric_limits<double>::infinity()) const;

  const MountedRobot& robot() const { return *robot_; }
  const CollisionWorld& world() const { return *world_; }
  const Config& lower() const { return lower_; }
  const Config& upper() const { return upper_; }

 private:
  // FCL objects for one query: a pool, so that concurrent checks never share one.
  struct Scratch {
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
    std::vector<Transform> transforms;
  };
  std::unique_ptr<Scratch> acquire() const;
  void release(std::unique_ptr<Scratch> s) const;
  // check_bounds, leaving the shape transforms in `transforms` (when it got that far).
  Validity check_bounds(const Config& q, std::vector<Transform>* transforms) const;

  std::shared_ptr<const CollisionWorld> world_;
  std::shared_ptr<const MountedRobot> robot_;
  Config lower_, upper_;
  mutable std::mutex pool_mutex_;
  mutable std::vector<std::unique_ptr<Scratch>> pool_;
};

// The most configurations a motion check samples: a segment that would need
// more (far-apart or non-finite endpoints, or a huge number of time steps) is
// refused unchecked, as invalid. 2^20: a few seconds of validity checks and
// ~40 MB of fractions and ranges for the one segment (2^24 was minutes and
// 2 GB). With the resolution's floor (default_motion_resolution) a segment
// across the whole workspace needs at most ~2^20 * (1 + pi reach/diagonal).
constexpr long kMaxMotionChecks = 1L << 20;

// Checks straight C-space segments. The step is chosen so that no point of the
// robot moves more than `resolution` metres between two checked configurations;
// segments that take a whole number of time steps are also checked at every
// tenth of a step, the instants at which plans are validated. Segments that
// need more than kMaxMotionChecks configurations are invalid.
class MotionValidator {
 public:
  MotionValidator(std::shared_ptr<const ValidityChecker> checker, double resolution);

  // The endpoints are assumed valid. `steps` is the segment's duration in time
  // steps (0 when not timed).
  bool check_motion(const Config& a, const Config& b, int steps = 0) const;
  double resolution() const { return resolution_; }
  const ValidityChecker& checker() const { return *checker_; }

 private:
  std::shared_ptr<const ValidityChecker> checker_;
  double resolution_;
};

// The default motion resolution: a quarter of the thinnest robot or obstacle
// feature, so that no feature can be stepped over, capped at 5 cm, and at
// least the workspace's diagonal times kMinResolutionFraction (input_checks.h):
// features thinner than four times that floor (0.5 mm in a 100 m hall) are
// checked at the floor, not at a quarter of their size. A cap, not a
// solution: such a sliver may be stepped over.
double default_motion_resolution(const RobotModel& model, const CollisionWorld& world);

}  // namespace mrmp
