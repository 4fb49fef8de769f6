// The request queue and the planner workers: a bounded queue (past its
// capacity a request is answered `busy`), workers that plan one job each on
// their workspace's roadmaps, cancels, and the shutdown that cancels what
// waits or runs.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "config.h"
#include "job.h"
#include "mrmp/store/roadmap_persistence.h"
#include "publisher.h"

namespace mrmp::server {

class Scheduler {
 public:
  Scheduler(const DaemonConfig& config, store::RoadmapPersistence& persistence,
            Publisher& publisher);

  // Starts max(1, `n`) workers.
  void start_workers(int n);
  // Whether a request of this id is queued or running.
  bool contains(const std::string& request_id) const;
  // Queues the job and publishes its queued status, or answers it `busy`.
  void enqueue(std::shared_ptr<Job> job);
  // A cancel from participant `sender`: only the one that sent the request
  // may cancel it.
  void cancel(const std::string& request_id, const std::string& client_id,
              const std::string& sender);
  // The jobs queued or running, by request id.
  std::vector<std::shared_ptr<Job>> jobs() const;
  int queue_depth() const;
  int busy_workers() const { return busy_workers_.load(); }
  uint64_t served() const { return served_.load(); }
  // Refuses new jobs, cancels the running ones, publishes the final status
  // of the queued ones and joins the workers.
  void shutdown();

 private:
  void work();
  void run_job(Job& job);
  // The job's plan, or the failed plan of what it threw; *snapshots gets the
  // roadmaps it changed, to be written after.
  Plan plan_guarded(Job& job, std::vector<store::RoadmapPersistence::Pending>* snapshots);
  // Plans under the workspace's planning lock and copies what changed.
  Plan plan_locked(Job& job, std::vector<store::RoadmapPersistence::Pending>* snapshots);

  const DaemonConfig& config_;
  store::RoadmapPersistence& persistence_;  // state_dir/roadmaps
  Publisher& publisher_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;  // queued or running, by request id
  bool closing_ = false;
  std::atomic<int> busy_workers_{0};
  std::atomic<uint64_t> served_{0};
  std::vector<std::thread> workers_;
};

}  // namespace mrmp::server
