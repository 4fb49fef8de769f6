#include "goal_batcher.h"

#include <spdlog/spdlog.h>

#include "mrmp/core/identifier.h"
#include "wire_checks.h"

namespace mrmp::server {

void GoalBatcher::on_goal(const msg::RobotGoal& g) {
  if (auto e = check_goal(g)) {
    spdlog::warn("robot goal {}/{} dropped: {}: {}", g.workspace.substr(0, 64),
                 g.robot.substr(0, 64), e->code, e->message);
    return;
  }
  auto key = std::make_pair(g.workspace, g.robot);
  auto it = goals_.find(key);
  if (it == goals_.end() && static_cast<int>(goals_.size()) >= config_.max_goals) {
    spdlog::error("robot goal {}/{} dropped: resource_limit: {} robot goals are held (max_goals)",
                  g.workspace, g.robot, goals_.size());
    return;
  }
  goal_times_[key] = Clock::now();
  if (it != goals_.end() && it->second.sequence_number == g.sequence_number &&
      it->second.goal.size() == g.goal.size() && it->second.goal == g.goal) {
    return;  // the same goal again (a re-delivered transient-local sample)
  }
  goals_[key] = g;
  spdlog::debug("robot goal: {}/{} team '{}' seq {}", g.workspace, g.robot, g.team_id,
                g.sequence_number);
  if (g.team_id.empty()) {
    Batch& b = batches_[g.workspace];
    if (b.robots.empty()) {
      b.due = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(config_.batch_window_s));
    }
    b.robots.insert(g.robot);
  }
}

void GoalBatcher::expire_goals() {
  const auto now = Clock::now();
  for (auto it = goal_times_.begin(); it != goal_times_.end();) {
    if (seconds_between(it->second, now) > config_.goal_ttl_s) {
      spdlog::info("robot goal {}/{} expired after {:.0f} s", it->first.first, it->first.second,
                   config_.goal_ttl_s);
      goals_.erase(it->first);
      it = goal_times_.erase(it);
    } else {
      ++it;
    }
  }
}

void GoalBatcher::flush_batches(bool all, const Workspaces& /*workspaces*/,
                                const std::function<void(const msg::TeamRequest&)>& submit) {
  const auto now = Clock::now();
  for (auto it = batches_.begin(); it != batches_.end();) {
    if (!all && it->second.due > now) {
      ++it;
      continue;
    }
    msg::TeamRequest r;
    r.request_id = "auto-" + std::to_string(++auto_requests_) + "-" + it->first;
    if (r.request_id.size() > kMaxIdentifierLength) r.request_id.resize(kMaxIdentifierLength);
    r.client_id = config_.server_id;
    r.workspace = it->first;
    // Auto requests carry no options: they plan with the workspace's.
    for (const std::string& robot : it->second.robots) {
      msg::AgentSpec a;
      a.id = robot;
      a.use_robot_goal = true;
      r.agents.push_back(a);
    }
    spdlog::info("auto mode: request {} plans {} robots of workspace '{}'", r.request_id,
                 r.agents.size(), r.workspace);
    it = batches_.erase(it);
    submit(r);
  }
}

}  // namespace mrmp::server
