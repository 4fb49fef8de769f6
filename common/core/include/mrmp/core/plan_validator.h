// An independent check of a plan against its scenario (docs/formats.md "Plan"). It
// re-derives motion, wrapping and geometry on its own and uses FCL only at the
// narrow-phase level, so that a bug in the planner's collision code cannot hide
// itself by also being the validator's.
#pragma once

#include <optional>
#include <string>

#include "mrmp/core/plan.h"
#include "mrmp/core/scenario.h"

namespace mrmp {

struct Violation {
  // One of: "not_solved", "missing_agent", "unknown_agent", "wrong_dimension",
  // "non_finite", "empty_path", "start_time", "start_mismatch", "goal_mismatch",
  // "time_decreasing", "velocity", "joint_limit", "bounds", "obstacle",
  // "robot_collision".
  std::string kind;
  double t = 0.0;       // time of the violation (s); 0 for structural kinds
  std::string agent;    // agent id (empty for "not_solved")
  std::string other;    // second agent for "robot_collision", else empty
  std::string message;  // one line, human readable, names agents, time, kind and detail
};

struct ValidationOptions {
  double sample_dt = 0.0;   // 0 means plan.time_step / 10
  double tolerance = 1e-6;  // for start/goal equality, velocity, joint limits and bounds
};

struct ValidationReport {
  std::optional<Violation> violation;
  long samples = 0;      // time instants at which the team was checked geometrically
  long pair_checks = 0;  // agent pairs tested for contact, summed over those instants
};

// Returns the first violation in time order, or none.
//
// Structural problems come first, in this order: "not_solved", "missing_agent",
// "unknown_agent" (also a second path with the same id), "wrong_dimension",
// "non_finite" (q or t), "empty_path". Everything else is ordered by time; ties
// go by the order of the kinds listed in Violation::kind, then by the order of
// the agents in the scenario.
//
// Times reported: 0 for "start_time" and "start_mismatch"; the arrival for
// "goal_mismatch"; the last consistent waypoint before the clock goes back for
// "time_decreasing"; the segment's start for "velocity"; the instant the
// straight segment crosses the limit for "joint_limit"; the sample instant for
// the geometric kinds.
//
// Throws std::invalid_argument when the scenario itself is inconsistent (an
// agent naming an unknown model, duplicate agent ids, start or goal of the
// wrong size) or the options are unusable (non-positive sampling step,
// negative tolerance).
ValidationReport validate_plan(const Scenario& scenario, const Plan& plan,
                               const ValidationOptions& options = {});

}  // namespace mrmp
