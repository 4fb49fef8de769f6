// Team::check_request: a request's checks before anything heavy is built,
// cheap ones first, in the order their errors are reported.
#include <cmath>
#include <tuple>
#include <utility>

#include "mrmp/core/input_checks.h"
#include "mrmp/core/planning_team.h"
#include "mrmp/core/robot_collision.h"
#include "mrmp/core/validity_checker.h"
#include "request_error.h"

namespace mrmp {

namespace {

using team_detail::invalid;

// The team's size.
std::optional<PlanError> check_team(const Scenario& sc, const RequestLimits& limits) {
  if (sc.agents.empty()) return invalid("empty_team", "the team has no agents");
  if (static_cast<int>(sc.agents.size()) > limits.max_agents) {
    return invalid("team_too_large", "team of " + std::to_string(sc.agents.size()) +
                                         " agents exceeds the limit of " +
                                         std::to_string(limits.max_agents));
  }
  return std::nullopt;
}

// Every planner option in its request-time range (the daemon's limits),
// from the option table, and the mode's invariants.
std::optional<PlanError> check_options(const PlannerOptions& o, const RequestLimits& limits) {
  if (auto e = check_planner_options(o, limits))
    return invalid(e->problem.code, e->problem.message);
  return std::nullopt;
}

// Agent i's model, start, goal and base, without the collision world.
std::optional<PlanError> check_agent(const Scenario& sc, size_t i) {
  const PlannerOptions& o = sc.planner;
  const Agent& a = sc.agents[i];
  auto it = sc.robot_models.find(a.model);
  if (it == sc.robot_models.end() || !it->second)
    return invalid("unknown_model", "unknown robot model '" + a.model + "'", a.id);
  const RobotModel& m = *it->second;
  if (auto e = check_model(m, a.model)) {
    e->agent = a.id;
    return e;
  }
  if (a.start.size() != m.dof() || a.goal.size() != m.dof()) {
    return invalid(
        "wrong_dimension",
        "start and goal need " + std::to_string(m.dof()) + " values for model '" + m.name() + "'",
        a.id);
  }
  if (!a.start.allFinite() || !a.goal.allFinite() || !a.base.xyz.allFinite() ||
      !a.base.rpy.allFinite()) {
    return invalid("non_finite", "start, goal and base must be finite", a.id);
  }
  if (auto e = check_config(m, a.start, i, "start", a.id)) return e;
  if (auto e = check_config(m, a.goal, i, "goal", a.id)) return e;
  // The plan's discretization: the straight motion alone, at full speed,
  // must fit in kMaxPlanSteps steps (its waypoints, and the validator's
  // samples, are counted in them).
  const double steps = m.motion_time(a.start, a.goal) / o.time_step;
  if (!(steps <= kMaxPlanSteps)) {
    return invalid("invalid_option",
                   "planner.time_step " + std::to_string(o.time_step) + " s: agents[" +
                       std::to_string(i) + "] needs at least " + std::to_string(steps) +
                       " steps from start to goal, above the cap of " +
                       std::to_string(kMaxPlanSteps) + " steps per plan",
                   a.id);
  }
  const std::string base = "agents[" + std::to_string(i) + "].base";
  if (!in_range(a.base.xyz))
    return invalid("invalid_option",
                   base + ".xyz must be within " + std::to_string(kMaxCoordinate) + " m", a.id);
  for (int k = 0; k < 3; ++k) {
    if (!angle_in_range(a.base.rpy[k]))
      return invalid("invalid_option",
                     base + ".rpy[" + std::to_string(k) + "] must be within " +
                         std::to_string(kMaxAngle) + " rad",
                     a.id);
  }
  return std::nullopt;
}

// Every agent's start and goal against the obstacles; the mounted robots
// into `robots`.
std::optional<PlanError> check_endpoints(const Scenario& sc,
                                         const std::shared_ptr<const CollisionWorld>& world,
                                         std::vector<std::shared_ptr<const MountedRobot>>* robots) {
  for (size_t i = 0; i < sc.agents.size(); ++i) {
    const Agent& a = sc.agents[i];
    const auto it = sc.robot_models.find(a.model);
    auto robot = std::make_shared<const MountedRobot>(it->second, a.base);
    ValidityChecker checker(world, robot);
    const std::string at = " (agents[" + std::to_string(i) + "].";
    if (Validity v = checker.check(a.start); v != Validity::kValid) {
      return invalid("invalid_start",
                     std::string("start is invalid: ") + to_string(v) + at + "start)", a.id);
    }
    if (Validity v = checker.check(a.goal); v == Validity::kObstacle) {
      // A well-formed request that simply cannot be achieved.
      return invalid("goal_in_collision", "goal collides with an obstacle" + at + "goal)", a.id);
    } else if (v != Validity::kValid) {
      return invalid("invalid_goal", std::string("goal is invalid: ") + to_string(v) + at + "goal)",
                     a.id);
    }
    robots->push_back(robot);
  }
  return std::nullopt;
}

// Distinct ids, and no two starts or two goals that overlap.
std::optional<PlanError> check_pairs(
    const Scenario& sc, const std::vector<std::shared_ptr<const MountedRobot>>& robots) {
  for (size_t i = 0; i < sc.agents.size(); ++i) {
    for (size_t j = i + 1; j < sc.agents.size(); ++j) {
      if (sc.agents[i].id == sc.agents[j].id)
        return invalid("duplicate_agent", "agent id used twice", sc.agents[i].id);
      if (robots_collide(*robots[i], sc.agents[i].start, *robots[j], sc.agents[j].start)) {
        return invalid("start_collision",
                       "starts of '" + sc.agents[i].id + "' and '" + sc.agents[j].id + "' overlap",
                       sc.agents[i].id);
      }
      if (robots_collide(*robots[i], sc.agents[i].goal, *robots[j], sc.agents[j].goal)) {
        return invalid("goal_collision",
                       "goals of '" + sc.agents[i].id + "' and '" + sc.agents[j].id + "' overlap",
                       sc.agents[i].id);
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<PlanError> Team::check_request(const Scenario& sc, const RequestLimits& limits,
                                             const Termination* termination,
                                             std::shared_ptr<const CollisionWorld>* world_io) {
  const PlannerOptions& o = sc.planner;
  const StopFn stop = termination ? termination->fn() : StopFn{};
  auto stopped = [&](const std::string& what) {
    const Status st = termination->stop_status();
    return invalid(to_string(st), std::string("stopped while ") + what + " (planner.time_limit " +
                                      std::to_string(o.time_limit) + " s)");
  };
  if (auto e = check_team(sc, limits)) return e;
  if (auto e = check_options(o, limits)) return e;
  const Workspace& ws = sc.workspace;
  if (auto e = check_workspace(ws)) return e;
  // Models and agents before the collision world, the heavy part: a request
  // refused for its numbers is refused at once.
  for (size_t i = 0; i < sc.agents.size(); ++i) {
    if (auto e = check_agent(sc, i)) return e;
  }
  if (stop && stop()) return stopped("checking the request");
  std::shared_ptr<const CollisionWorld> world = world_io ? *world_io : nullptr;
  if (!world) {
    world = termination ? std::make_shared<const CollisionWorld>(ws, stop, termination->deadline())
                        : std::make_shared<const CollisionWorld>(ws);
    if (!world->complete()) return stopped("building the collision world");
    if (world_io) *world_io = world;
  }
  std::vector<std::shared_ptr<const MountedRobot>> robots;
  if (auto e = check_endpoints(sc, world, &robots)) return e;
  return check_pairs(sc, robots);
}

}  // namespace mrmp
