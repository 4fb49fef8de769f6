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
  // One of: "invalid_options", "invalid_scenario", "not_solved",
  // "invalid_plan", "missing_agent", "unknown_agent", "wrong_dimension",
  // "non_finite", "empty_path", "too_many_samples", "start_time",
  // "start_mismatch", "goal_mismatch", "time_decreasing", "velocity",
  // "joint_limit", "bounds", "obstacle", "robot_collision".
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

// Returns the first violation in time order, or none. Never throws on any
// scenario, plan or options: unusable input is a violation too.
//
// Unusable input comes first: "invalid_options" (sample_dt or tolerance
// negative or not finite), then "invalid_scenario" (the scenario's numbers
// out of range, see input_checks.h; an agent naming an unknown model;
// duplicate agent ids; start or goal of the wrong size), the message naming
// the field (e.g. `agents[2].start[2]`).
//
// Structural problems follow, in this order: "not_solved", "invalid_plan"
// (time_step not positive and finite), "missing_agent", "unknown_agent"
// (also a second path with the same id), "wrong_dimension", "non_finite"
// (q or t), "invalid_plan" (a yaw or joint beyond kMaxAngle, naming
// `agents[p].waypoints[k].q[j]`), "empty_path". Then "too_many_samples"
// when the horizon (up to the earliest waypoint problem) over the sampling
// step needs more than kMaxValidationSamples instants: refused before any
// sampling. Everything else is ordered by time; ties go by the order of the
// timed kinds listed in Violation::kind, then by the order of the agents in
// the scenario.
//
// Times reported: 0 for the kinds above and for "start_time" and
// "start_mismatch"; the arrival for "goal_mismatch"; the last consistent
// waypoint before the clock goes back for "time_decreasing"; the segment's
// start for "velocity"; the instant the straight segment crosses the limit
// for "joint_limit"; the sample instant for the geometric kinds.
ValidationReport validate_plan(const Scenario& scenario, const Plan& plan,
                               const ValidationOptions& options = {});

}  // namespace mrmp
