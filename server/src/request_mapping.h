// From a team request on the wire to the scenario the planners take: the
// workspace's models and planner defaults, the agents (inline, or from the
// robots' latest goals, by robot or by team id) and the request's options.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "mrmp/dds/topics.h"
#include "mrmp/core/scenario.h"
#include "wire_checks.h"

namespace mrmp::server {

// Robot goals by (workspace, robot).
using GoalMap = std::map<std::pair<std::string, std::string>, msg::RobotGoal>;

struct MappedRequest {
  Scenario scenario;
  std::vector<std::string> robots;                 // the team, in the scenario's order
  bool from_robot_goals = false;                   // some agent's goal came from mrmp/robot_goal
  std::map<std::string, uint32_t> goal_sequences;  // robot -> the goal's sequence_number
};

// The request on workspace `base` (its workspace, models and planner
// defaults), or the error for its status. Option values are taken as given
// here; Team::check_request bounds them when the request is planned.
std::variant<MappedRequest, WireError> map_request(const msg::TeamRequest& r, const Scenario& base,
                                                   const GoalMap& goals);

}  // namespace mrmp::server
