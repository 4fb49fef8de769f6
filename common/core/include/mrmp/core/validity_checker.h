// Validity of single configurations of one mounted robot, and why one is invalid.
#pragma once

#include <fcl/fcl.h>

#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include "mrmp/core/collision_world.h"
#include "mrmp/core/mounted_robot.h"

namespace mrmp {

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

}  // namespace mrmp
