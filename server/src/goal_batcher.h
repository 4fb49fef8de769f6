// The robots' goals from mrmp/robot_goal, held by (workspace, robot) until
// they expire, and auto mode: goals without a team id are batched per
// workspace for batch_window_s, then planned together as one request.
// I/O thread only.
#pragma once

#include <functional>
#include <map>
#include <set>
#include <string>

#include "clock.h"
#include "config.h"
#include "mrmp/dds/topics.h"
#include "request_mapping.h"
#include "workspaces.h"

namespace mrmp::server {

class GoalBatcher {
 public:
  explicit GoalBatcher(const DaemonConfig& config) : config_(config) {}

  // Holds the goal (past max_goals a new robot's is dropped); a goal
  // without a team id joins its workspace's batch.
  void on_goal(const msg::RobotGoal& g);
  // Forgets the goals not renewed for goal_ttl_s.
  void expire_goals();
  // Hands each batch that is due (every batch with `all`) to `submit` as an
  // auto-mode request with its workspace's planner defaults.
  void flush_batches(bool all, const Workspaces& workspaces,
                     const std::function<void(const msg::TeamRequest&)>& submit);
  const GoalMap& goals() const { return goals_; }

 private:
  struct Batch {
    Clock::time_point due;
    std::set<std::string> robots;
  };

  const DaemonConfig& config_;
  GoalMap goals_;
  std::map<std::pair<std::string, std::string>, Clock::time_point> goal_times_;
  std::map<std::string, Batch> batches_;  // auto mode, by workspace
  long auto_requests_ = 0;
};

}  // namespace mrmp::server
