// The static obstacles of a workspace, in an FCL broadphase manager.
#pragma once

#include <fcl/fcl.h>

#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "mrmp/core/scenario.h"

namespace mrmp {

// The static obstacles of a workspace. Immutable after construction; queries are thread-safe.
class CollisionWorld {
 public:
  explicit CollisionWorld(const Workspace& workspace);
  // The same, checking `stop` every few thousand obstacles: when it says
  // stop, the world is left incomplete (complete() false, and unusable).
  // With a `deadline`, the broadphase's bulk build (not interruptible, and
  // estimated to take about as long as making the obstacles' FCL objects) is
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

}  // namespace mrmp
