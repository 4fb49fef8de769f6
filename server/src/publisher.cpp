#include "publisher.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>

#include "mrmp/core/identifier.h"
#include "mrmp/dds/partitions.h"

namespace mrmp::server {

Publisher::WorkspaceWriters::WorkspaceWriters(Endpoints& dds, const std::string& workspace)
    : publisher(dds.participant, {dds::workspace_partition(workspace)}),
      plan(publisher, dds.plan_topic, dds::plan_qos()),
      status(publisher, dds.status_topic, dds::request_status_qos()) {}

Publisher::Publisher(const DaemonConfig& config, uint64_t epoch, Endpoints& dds)
    : config_(config), epoch_(epoch), dds_(dds) {
  for (const std::string& w : config.owns) open_workspace(w);
}

void Publisher::open_workspace(const std::string& workspace) {
  std::lock_guard<std::mutex> lock(writers_mutex_);
  if (writers_.count(workspace)) return;
  writers_.emplace(workspace, std::make_unique<WorkspaceWriters>(dds_, workspace));
  spdlog::debug("writers of workspace '{}' in partition {}", workspace,
                dds::workspace_partition(workspace));
}

const Publisher::WorkspaceWriters* Publisher::writers_of(const std::string& workspace) const {
  std::lock_guard<std::mutex> lock(writers_mutex_);
  auto it = writers_.find(workspace);
  return it == writers_.end() ? nullptr : it->second.get();
}

const dds::Writer<mrmp_msg_RequestStatus>& Publisher::status_writer_of(
    const std::string& workspace) const {
  const WorkspaceWriters* w = writers_of(workspace);
  return w ? w->status : dds_.global_status_writer;
}

void Publisher::publish_plans(Job& job, const Plan& plan) {
  // An invalid request from a planner front end never reaches the robots'
  // plan topics, so their previous plans stay. Every other outcome, and any
  // outcome of a request built from the robots' own goals, tells each robot.
  if (plan.status == Status::kInvalidRequest && !job.from_robot_goals) return;
  const WorkspaceWriters* writers = writers_of(job.workspace_name);
  if (!writers) {
    spdlog::error("plans of {}: workspace '{}' has no partition writer", job.request_id,
                  job.workspace_name);
    return;
  }
  for (const Agent& a : job.scenario.agents) {
    msg::RobotPlan rp;
    rp.workspace = job.workspace_name;
    rp.robot = a.id;
    rp.request_id = job.request_id;
    // The epoch in the high half: revisions rise across restarts on one state dir.
    rp.plan_revision = (epoch_ << 32) | (plans_published_.fetch_add(1) + 1);
    rp.server_id = config_.server_id;
    rp.epoch = epoch_;
    auto seq = job.goal_sequences.find(a.id);
    rp.goal_sequence = seq == job.goal_sequences.end() ? 0 : seq->second;
    rp.status = msg::to_msg(plan.status);
    rp.algorithm = to_string(plan.algorithm);
    rp.objective = to_string(plan.objective);
    rp.time_step = plan.time_step;
    for (const AgentPath& p : plan.agents) {
      if (p.id == a.id) rp.waypoints = p.waypoints;
    }
    rp.team = job.robots;
    rp.team_cost = plan.cost;
    rp.lower_bound = plan.lower_bound;
    rp.planning_time_s = plan.stats.planning_time_s;
    rp.conflict_tree_nodes = plan.stats.conflict_tree_nodes;
    rp.roadmap_growths = plan.stats.roadmap_growths;
    rp.reused_plan = plan.stats.reused;
    auto v = plan.stats.roadmap_vertices.find(a.id);
    rp.roadmap_vertices = v == plan.stats.roadmap_vertices.end() ? 0 : v->second;
    try {
      auto m = msg::to_msg(rp);
      dds_return_t rc = writers->plan.try_write(m.get());
      if (rc < 0) spdlog::error("plan of {}: write failed: {}", a.id, dds_strretcode(rc));
    } catch (const std::length_error& e) {
      spdlog::error("plan of {} does not fit the wire type: {}", a.id, e.what());
    }
  }
}

void Publisher::publish_final(Job& job, const Plan& plan) {
  msg::RequestStatus s;
  s.request_id = job.request_id;
  s.client_id = job.client_id;
  s.server_id = config_.server_id;
  s.workspace = job.workspace_name;
  s.state = plan.status == Status::kSolved      ? mrmp_msg_STATE_SOLVED
            : plan.status == Status::kCancelled ? mrmp_msg_STATE_CANCELLED
                                                : mrmp_msg_STATE_FAILED;
  s.status = msg::to_msg(plan.status);
  if (plan.error) {
    s.error_code = plan.error->code;
    s.message = plan.error->message;
    s.agent = plan.error->agent;
  }
  s.elapsed_s = seconds_between(job.received, Clock::now());
  s.conflict_tree_nodes = plan.stats.conflict_tree_nodes;
  long vertices = 0;
  for (const auto& [id, n] : plan.stats.roadmap_vertices) vertices += n;
  s.roadmap_vertices = vertices;
  s.roadmap_growths = plan.stats.roadmap_growths;
  s.best_cost = plan.status == Status::kSolved ? plan.cost : 0.0;
  s.lower_bound = plan.lower_bound;
  if (plan.status != Status::kInvalidRequest) s.robots = job.robots;
  std::lock_guard<std::mutex> lock(job.status_mutex);
  job.finished = true;
  publish_status(s);
}

void Publisher::publish_queued(Job& job) {
  msg::RequestStatus s;
  s.request_id = job.request_id;
  s.client_id = job.client_id;
  s.server_id = config_.server_id;
  s.workspace = job.workspace_name;
  s.state = mrmp_msg_STATE_QUEUED;
  std::lock_guard<std::mutex> lock(job.status_mutex);
  if (!job.started && !job.finished) publish_status(s);
}

void Publisher::publish_progress(const std::vector<std::shared_ptr<Job>>& jobs) {
  for (const auto& job : jobs) {
    std::lock_guard<std::mutex> lock(job->status_mutex);
    if (!job->started || job->finished) continue;
    msg::RequestStatus s;
    s.request_id = job->request_id;
    s.client_id = job->client_id;
    s.server_id = config_.server_id;
    s.workspace = job->workspace_name;
    s.state = mrmp_msg_STATE_PLANNING;
    s.elapsed_s = seconds_between(job->received, Clock::now());
    s.conflict_tree_nodes = job->progress.conflict_tree_nodes.load();
    s.roadmap_vertices = job->progress.roadmap_vertices.load();
    s.roadmap_growths = job->progress.roadmap_growths.load();
    s.best_cost = job->progress.best_cost.load();
    s.lower_bound = job->progress.lower_bound.load();
    publish_status(s);
  }
}

void Publisher::publish_status(const msg::RequestStatus& s) {
  const dds::Writer<mrmp_msg_RequestStatus>& writer = status_writer_of(s.workspace);
  try {
    auto m = msg::to_msg(s);
    dds_return_t rc = writer.try_write(m.get());
    if (rc < 0) spdlog::error("status of {}: write failed: {}", s.request_id, dds_strretcode(rc));
  } catch (const std::length_error& e) {
    spdlog::error("status of {} does not fit the wire type: {}", s.request_id, e.what());
  }
  if (s.final()) {
    std::lock_guard<std::mutex> lock(finished_mutex_);
    finished_statuses_.push_back(Finished{Clock::now(), s.request_id, &writer});
  }
}

void Publisher::publish_server_status(const msg::ServerStatus& s) {
  try {
    auto m = msg::to_msg(s);
    dds_.server_writer.try_write(m.get());
  } catch (const std::length_error& e) {
    spdlog::error("server status does not fit the wire type: {}", e.what());
  }
}

void Publisher::reject(const msg::TeamRequest& r, mrmp_msg_PlanStatus status, const WireError& e) {
  spdlog::warn("request {} from '{}' rejected: {}: {}{}", r.request_id, r.client_id, e.code,
               e.message, e.agent.empty() ? "" : " (agent " + e.agent + ")");
  msg::RequestStatus s;
  s.request_id = r.request_id;
  s.client_id = r.client_id;
  s.server_id = config_.server_id;
  s.workspace = r.workspace;
  s.state = mrmp_msg_STATE_FAILED;
  s.status = status;
  s.error_code = e.code;
  s.message = e.message;
  s.agent = e.agent;
  publish_status(s);
}

void Publisher::workspace_failed(const std::string& name, uint64_t revision,
                                 const std::string& code, const std::string& message) {
  spdlog::error("workspace '{}' revision {} rejected: {}: {}", name, hex(revision), code, message);
  msg::RequestStatus s;
  s.request_id = "workspace:" + name;
  if (s.request_id.size() > kMaxIdentifierLength) s.request_id.resize(kMaxIdentifierLength);
  s.server_id = config_.server_id;
  s.workspace = name.size() > kMaxIdentifierLength ? "" : name;
  s.state = mrmp_msg_STATE_FAILED;
  s.status = code == "resource_limit" ? mrmp_msg_STATUS_BUSY : mrmp_msg_STATUS_INVALID_REQUEST;
  s.error_code = code;
  s.message = message;
  publish_status(s);
}

void Publisher::expire_statuses() {
  const auto now = Clock::now();
  std::lock_guard<std::mutex> lock(finished_mutex_);
  while (!finished_statuses_.empty() &&
         seconds_between(finished_statuses_.front().at, now) > config_.status_retention_s) {
    mrmp_msg_RequestStatus key{};
    msg::set(key.request_id, finished_statuses_.front().request_id, "request_id");
    finished_statuses_.front().writer->unregister(key);
    finished_statuses_.pop_front();
  }
}

void Publisher::wait_for_acks() {
  // Two seconds in all: the participant's writers (every partition's) at once.
  dds_wait_for_acks(dds_.global_status_writer.get(), DDS_SECS(1));
  std::lock_guard<std::mutex> lock(writers_mutex_);
  const dds_time_t until = dds_time() + DDS_SECS(1);
  for (const auto& [name, w] : writers_) {
    const dds_duration_t left = std::max<dds_duration_t>(0, until - dds_time());
    dds_wait_for_acks(w->status.get(), left);
    dds_wait_for_acks(w->plan.get(), left);
  }
}

}  // namespace mrmp::server
