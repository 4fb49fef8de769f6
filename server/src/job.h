// A request the daemon has taken: the scenario it plans, the team, the
// robot goals it answers, and its state on the way to its final status.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

#include "clock.h"
#include "mrmp/dds/topics.h"
#include "mrmp/core/team.h"
#include "request_mapping.h"
#include "wire_checks.h"
#include "workspaces.h"

namespace mrmp::server {

struct Job {
  std::string request_id, client_id, workspace_name;
  std::string requester;  // the participant that sent the request (GUID), empty for auto mode
  std::map<std::string, uint32_t> goal_sequences;  // robot -> the goal this request answers
  std::shared_ptr<WorkspaceState> workspace;
  Scenario scenario;
  std::vector<std::string> robots;
  std::atomic<bool> cancel{false};
  Progress progress;
  Clock::time_point received = Clock::now();
  bool from_robot_goals = false;  // some agent's goal came from mrmp/robot_goal
  std::mutex status_mutex;        // orders progress updates before the final status
  bool finished = false;
  bool started = false;
};

// The job of a team request on one of `workspaces`, its agents from the
// request or from `goals`; or the error for the request's status.
std::variant<std::shared_ptr<Job>, WireError> resolve(const msg::TeamRequest& r,
                                                      const Workspaces& workspaces,
                                                      const GoalMap& goals);

}  // namespace mrmp::server
