#include "scheduler.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <new>

#include "mrmp/core/planner.h"

namespace mrmp::server {

namespace {

// A plan's outcome in the log.
void log_outcome(const Job& job, const Plan& plan) {
  if (plan.status == Status::kSolved) {
    spdlog::info(
        "request {}: solved by {} in {:.3f} s, cost {:.3f} (bound {:.3f}), {} CT nodes, "
        "{} growths{}",
        job.request_id, to_string(plan.algorithm), plan.stats.planning_time_s, plan.cost,
        plan.lower_bound, plan.stats.conflict_tree_nodes, plan.stats.roadmap_growths,
        plan.stats.reused ? " (the plan memo's: a repeat on unchanged roadmaps)" : "");
  } else {
    spdlog::warn(
        "request {}: {}: {}{}", job.request_id, to_string(plan.status),
        plan.error ? plan.error->code + ": " + plan.error->message : "",
        plan.error && !plan.error->agent.empty() ? " (agent " + plan.error->agent + ")" : "");
  }
}

}  // namespace

Scheduler::Scheduler(const DaemonConfig& config, store::RoadmapPersistence& persistence,
                     Publisher& publisher)
    : config_(config), persistence_(persistence), publisher_(publisher) {}

void Scheduler::start_workers(int n) {
  for (int i = 0; i < std::max(1, n); ++i) workers_.emplace_back([this] { work(); });
}

bool Scheduler::contains(const std::string& request_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return jobs_.count(request_id) > 0;
}

void Scheduler::enqueue(std::shared_ptr<Job> job) {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (closing_ || static_cast<int>(queue_.size()) >= config_.queue_capacity) {
      lock.unlock();
      msg::TeamRequest r;
      r.request_id = job->request_id;
      r.client_id = job->client_id;
      r.workspace = job->workspace_name;
      return publisher_.reject(
          r, mrmp_msg_STATUS_BUSY,
          WireError{"busy",
                    closing_ ? "the daemon is shutting down"
                             : "the request queue is full (" +
                                   std::to_string(config_.queue_capacity) + " waiting)",
                    ""});
    }
    queue_.push_back(job);
    jobs_[job->request_id] = job;
  }
  publisher_.publish_queued(*job);
  cv_.notify_one();
}

void Scheduler::cancel(const std::string& request_id, const std::string& client_id,
                       const std::string& sender) {
  if (auto e = check_cancel(request_id, client_id)) {
    spdlog::warn("cancel dropped: {}: {}", e->code, e->message);
    return;
  }
  std::shared_ptr<Job> job;
  bool was_queued = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = jobs_.find(request_id);
    if (it == jobs_.end()) {
      spdlog::info("cancel of {}: not queued or running", request_id);
      return;
    }
    // Only the participant that sent a request may cancel it (under DDS
    // Security a participant's identity is authenticated).
    if (it->second->requester.empty() || sender.empty() || sender != it->second->requester) {
      spdlog::warn("cancel of {} from participant {} refused: the request came from {}", request_id,
                   sender.empty() ? "(unknown)" : sender,
                   it->second->requester.empty() ? "the daemon's auto mode"
                                                 : "participant " + it->second->requester);
      return;
    }
    job = it->second;
    auto q = std::find(queue_.begin(), queue_.end(), job);
    if (q != queue_.end()) {
      queue_.erase(q);
      jobs_.erase(it);
      was_queued = true;
    }
  }
  job->cancel.store(true);
  spdlog::info("cancel of {} ({})", request_id, was_queued ? "was queued" : "running");
  if (was_queued) {
    Plan p = failed_plan(Status::kCancelled, PlanError{"cancelled", "cancelled while queued", ""});
    publisher_.publish_final(*job, p);
  }
}

std::vector<std::shared_ptr<Job>> Scheduler::jobs() const {
  std::vector<std::shared_ptr<Job>> out;
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [id, job] : jobs_) out.push_back(job);
  return out;
}

int Scheduler::queue_depth() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(queue_.size());
}

void Scheduler::work() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return closing_ || !queue_.empty(); });
      if (queue_.empty()) return;
      job = queue_.front();
      queue_.pop_front();
    }
    busy_workers_.fetch_add(1);
    run_job(*job);
    busy_workers_.fetch_sub(1);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      jobs_.erase(job->request_id);
    }
    served_.fetch_add(1);
  }
}

void Scheduler::run_job(Job& job) {
  {
    std::lock_guard<std::mutex> lock(job.status_mutex);
    job.started = true;
  }
  std::vector<store::RoadmapPersistence::Pending> snapshots;
  Plan plan = plan_guarded(job, &snapshots);
  if (plan.stats.planning_time_s == 0.0)
    plan.stats.planning_time_s = seconds_between(job.received, Clock::now());
  log_outcome(job, plan);
  publisher_.publish_plans(job, plan);
  publisher_.publish_final(job, plan);
  if (!snapshots.empty()) persistence_.write(std::move(snapshots));
}

Plan Scheduler::plan_guarded(Job& job, std::vector<store::RoadmapPersistence::Pending>* snapshots) {
  try {
    return plan_locked(job, snapshots);
  } catch (const std::bad_alloc&) {
    spdlog::error("request {}: out of memory", job.request_id);
    return failed_plan(Status::kInternalError,
                       PlanError{"out_of_memory", "out of memory while planning", ""});
  } catch (const std::exception& e) {
    spdlog::error("request {}: internal error: {}", job.request_id, e.what());
    return failed_plan(Status::kInternalError, PlanError{"internal_error", e.what(), ""});
  } catch (...) {
    spdlog::error("request {}: internal error: unknown exception", job.request_id);
    return failed_plan(Status::kInternalError,
                       PlanError{"internal_error", "unknown exception", ""});
  }
}

Plan Scheduler::plan_locked(Job& job, std::vector<store::RoadmapPersistence::Pending>* snapshots) {
  Plan plan;
  std::lock_guard<std::mutex> planning(job.workspace->planning);
  PlanContext ctx;
  ctx.cancel = &job.cancel;
  ctx.roadmaps = &job.workspace->roadmaps;
  ctx.progress = &job.progress;
  ctx.limits = config_.limits;
  ctx.reuse_plans = config_.reuse_plans;
  if (job.cancel.load()) {
    plan = failed_plan(Status::kCancelled, PlanError{"cancelled", "cancelled", ""});
  } else {
    plan = plan_team(job.scenario, ctx);
  }
  // Copy what changed while planning is locked out; write after.
  *snapshots = persistence_.collect(job.workspace->roadmaps);
  std::vector<msg::RoadmapInfo> info = roadmap_info_of(job.workspace->roadmaps);
  std::lock_guard<std::mutex> lock(job.workspace->info_mutex);
  job.workspace->roadmap_info = std::move(info);
  return plan;
}

void Scheduler::shutdown() {
  std::vector<std::shared_ptr<Job>> queued;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
    queued.assign(queue_.begin(), queue_.end());
    queue_.clear();
    for (const auto& [id, job] : jobs_) job->cancel.store(true);
    for (const auto& job : queued) jobs_.erase(job->request_id);
  }
  cv_.notify_all();
  for (const auto& job : queued) {
    publisher_.publish_final(
        *job,
        failed_plan(Status::kCancelled, PlanError{"shutdown", "the daemon is shutting down", ""}));
  }
  for (std::thread& t : workers_) t.join();
  workers_.clear();
}

}  // namespace mrmp::server
