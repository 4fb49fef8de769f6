// Checks of the identifiers in samples from the network, before the daemon
// keeps or acts on anything of them (see mrmp/core/identifier.h).
#pragma once

#include <optional>
#include <string>

#include "mrmp/dds/topics.h"

namespace mrmp::server {

// An error for a request's status: code, message, and the agent it is about.
struct WireError {
  std::string code, message, agent;
};

// Request, client, workspace and team ids, and every agent's id and model.
std::optional<WireError> check_request_ids(const msg::TeamRequest& r);
// Workspace, robot, model and team ids of a robot goal.
std::optional<WireError> check_goal(const msg::RobotGoal& g);
// The request and client ids of a cancel.
std::optional<WireError> check_cancel(const std::string& request_id, const std::string& client_id);

}  // namespace mrmp::server
