// The one angle convention of the core, shared by the planner, the roadmap
// interpolation, the request checks and the plan validator, for every yaw
// (planar and free-flyer robots) and every revolute or continuous joint:
//
// - an angle is in radians and finite, with |angle| <= kMaxAngle; a larger
//   one is refused where it enters (a request's start, goal or mounting, a
//   model's joint limits, a plan's waypoint), naming its field;
// - a wrapped dimension (yaw) is brought to [-pi, pi) by wrap_angle, and the
//   turn between two yaws is the shortest one, shortest_turn.
//
// Why a cap: past about 1e15 rad the spacing of doubles exceeds 2 pi, so an
// angle no longer names a direction; wrap_angle(a) adds pi before reducing,
// which at 1e300 lost the pi and put the planner's yaw half a turn from the
// validator's. Within kMaxAngle a double's spacing is at most 1.2e-10 rad, so
// wrap_angle and shortest_turn agree to ~2.5e-10 rad, far inside the
// validator's tolerance (1e-6).
#pragma once

#include <cmath>

namespace mrmp {

// The largest magnitude (rad) an angle may have anywhere in a request or plan.
constexpr double kMaxAngle = 1e6;

// True if `a` is a usable angle: finite and |a| <= kMaxAngle.
inline bool angle_in_range(double a) {
  return std::isfinite(a) && std::abs(a) <= kMaxAngle;
}

// Wraps an angle to [-pi, pi). The planner's wrapping (RobotModel::normalize,
// difference and interpolate, roadmap edges); its arithmetic is unchanged so
// that plans stay the same bit for bit.
double wrap_angle(double a);

// The shortest turn equivalent to `d`, in [-pi, pi] (IEEE remainder, exact):
// the validator's way of comparing yaws, computed independently of
// wrap_angle on purpose, so that a wrapping bug in one shows up in the other.
inline double shortest_turn(double d) {
  return std::remainder(d, 2.0 * M_PI);
}

}  // namespace mrmp
