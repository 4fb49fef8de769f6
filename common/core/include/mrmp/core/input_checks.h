// Bounds on the numbers a request or a plan may carry, and the checks that
// apply them before anything reaches FCL, Eigen's solvers or a sample loop.
// Every check names the offending field the way the scenario document spells
// it (docs/formats.md): `workspace.obstacles[3].pose`,
// `robot_models.arm.joints[1] (wrist).limits`, `agents[2].start[2]`.
// The values and their reasons: docs/limits-core.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mrmp/core/angle.h"
#include "mrmp/core/geometry.h"
#include "mrmp/core/plan.h"
#include "mrmp/core/robot_model.h"
#include "mrmp/core/scenario.h"

namespace mrmp {

// The largest magnitude (m) of any coordinate: workspace bounds, poses, shape
// sizes and every point of a placed shape. 1000 km: far beyond any cell, and
// small enough that FCL's and the validator's arithmetic (squared distances,
// box corners, products of transforms) stays finite, with doubles spaced
// 1.2e-10 m apart at the cap.
constexpr double kMaxCoordinate = 1e6;

// The smallest planner.time_step (s), and of a plan read from a file: the
// default of RequestLimits::min_time_step.
constexpr double kMinTimeStep = 1e-3;

// The most time instants validate_plan samples (plan horizon / sample_dt + 1):
// 2^20, a plan of 29 h at the default tenth of a 0.1 s step. Past it the plan
// is refused (`too_many_samples`) before any sampling.
constexpr long kMaxValidationSamples = 1L << 20;

// The most time steps a plan may span (planner.time_step each): an agent
// whose straight motion from start to goal alone takes more is refused up
// front (`invalid_option`, naming planner.time_step), and the space-time
// searches never look past it. 2^18 steps is 7.3 h at the default 0.1 s
// step, 262 s at the smallest allowed step (1 ms).
constexpr int kMaxPlanSteps = 1 << 18;

// The motion-check resolution never goes below the workspace's diagonal
// times this (2^-20, about 1e-6): a straight segment across the whole
// workspace is then at most ~2^20 resolution steps, whatever the thinnest
// feature (a 1 nm obstacle asked for 2.5e-10 m and billions of samples).
constexpr double kMinResolutionFraction = 1.0 / static_cast<double>(1 << 20);

// True if every entry of v is finite and at most `cap` in magnitude.
bool in_range(const Eigen::Ref<const Eigen::VectorXd>& v, double cap = kMaxCoordinate);
// The same for a placed transform: finite rotation entries, translation within kMaxCoordinate.
bool in_range(const Transform& t);

// Why a shape cannot be used, or nothing: its pose (finite, xyz within
// kMaxCoordinate, rpy within kMaxAngle), its dimensions (positive, finite,
// within kMaxCoordinate) and, for a mesh, its triangles (indices in range)
// and every scaled vertex (finite and within kMaxCoordinate). The message
// starts with `field`.
std::optional<std::string> shape_problem(const Shape& s, const std::string& field);

// invalid_workspace naming the field: bounds finite with min < max and
// within kMaxCoordinate; every obstacle usable (shape_problem) and its
// world bounds finite.
std::optional<PlanError> check_workspace(const Workspace& ws);

// invalid_model naming the field: every shape usable, every joint's origin
// in range, its axis finite and not zero, its limits within kMaxAngle with
// lower <= upper, and the model's reach finite.
std::optional<PlanError> check_model(const RobotModel& m, const std::string& key);

// The field of a configuration entry: "agents[2].start[1]".
std::string config_field(size_t agent, const char* which, Eigen::Index i);

// invalid_start / invalid_goal naming the field when a configuration entry is
// out of range: a wrapped (yaw) dimension or a joint beyond kMaxAngle, a
// position beyond kMaxCoordinate. `which` is "start" or "goal".
std::optional<PlanError> check_config(const RobotModel& m, const Config& q, size_t agent,
                                      const char* which, const std::string& agent_id);

}  // namespace mrmp
