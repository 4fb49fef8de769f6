// Checks of straight C-space segments, and their default resolution.
#pragma once

#include <memory>

#include "mrmp/core/collision_world.h"
#include "mrmp/core/robot_model.h"
#include "mrmp/core/validity_checker.h"

namespace mrmp {

// The most configurations a motion check samples: a segment that would need
// more (far-apart or non-finite endpoints, or a huge number of time steps) is
// refused unchecked, as invalid. 2^20: by estimate a few seconds of validity
// checks and ~40 MB of fractions and ranges for the one segment. With the
// resolution's floor (default_motion_resolution) a segment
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
