// What the daemon writes: each robot's plan on mrmp/plan, a request's
// statuses on mrmp/request_status (queued, planning, final, rejected, and a
// workspace's rejection), and mrmp/server_status. Final statuses are
// unregistered status_retention_s after they went out. Plans and statuses
// go out in their workspace's partition, on writers made when the workspace
// is first owned or served; a status about a workspace without them (an
// unknown, unowned or invalid name) goes out in the default partition.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "clock.h"
#include "config.h"
#include "endpoints.h"
#include "job.h"
#include "wire_checks.h"

namespace mrmp::server {

class Publisher {
 public:
  // Writes with the writers of `dds`; plan revisions carry `epoch`.
  Publisher(const DaemonConfig& config, uint64_t epoch, Endpoints& dds);

  // Each robot of the job's team: its plan, or the outcome without one.
  void publish_plans(Job& job, const Plan& plan);
  // The job's final status; no progress status follows it.
  void publish_final(Job& job, const Plan& plan);
  // The job's queued status, unless it has started already.
  void publish_queued(Job& job);
  // A planning status for each job of `jobs` that runs.
  void publish_progress(const std::vector<std::shared_ptr<Job>>& jobs);
  void publish_status(const msg::RequestStatus& s);
  void publish_server_status(const msg::ServerStatus& s);
  // A request refused before it became a job.
  void reject(const msg::TeamRequest& r, mrmp_msg_PlanStatus status, const WireError& e);
  // A workspace sample refused, under the request id "workspace:<name>".
  void workspace_failed(const std::string& name, uint64_t revision, const std::string& code,
                        const std::string& message);
  // Unregisters the final statuses older than status_retention_s.
  void expire_statuses();
  // Lets readers acknowledge the final statuses and plans (at shutdown).
  void wait_for_acks();
  // Makes the plan and status writers of `workspace`'s partition unless they
  // exist: for each owned and each served workspace (a checked identifier).
  void open_workspace(const std::string& workspace);

 private:
  // The writers of one workspace's partition.
  struct WorkspaceWriters {
    WorkspaceWriters(Endpoints& dds, const std::string& workspace);
    dds::Publisher publisher;
    dds::Writer<mrmp_msg_RobotPlan> plan;
    dds::Writer<mrmp_msg_RequestStatus> status;
  };
  // The writers of `workspace`, or null when open_workspace did not make them.
  const WorkspaceWriters* writers_of(const std::string& workspace) const;
  const dds::Writer<mrmp_msg_RequestStatus>& status_writer_of(const std::string& workspace) const;

  const DaemonConfig& config_;
  const uint64_t epoch_;  // this run's, on config.state_dir
  Endpoints& dds_;
  std::atomic<uint64_t> plans_published_{0};  // this run's; the low half of plan_revision

  // Never erased while the daemon runs: a pointer to one stays valid.
  std::map<std::string, std::unique_ptr<WorkspaceWriters>> writers_;
  mutable std::mutex writers_mutex_;

  // Final statuses, unregistered after status_retention_s by the writer
  // that wrote them.
  struct Finished {
    Clock::time_point at;
    std::string request_id;
    const dds::Writer<mrmp_msg_RequestStatus>* writer;
  };
  std::deque<Finished> finished_statuses_;
  std::mutex finished_mutex_;
};

}  // namespace mrmp::server
