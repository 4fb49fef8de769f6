// mrmpd: the long-running planning service on Cyclone DDS.
//
// Threads: one I/O thread runs a waitset over the input topics (workspace,
// robot_goal, team_request, cancel, ping) and does no planning; a pool of
// workers plans. Requests wait in a bounded queue; past its capacity they are
// answered `busy`. Each workspace keeps its roadmaps across requests
// (RoadmapSet); requests on one workspace plan one at a time on them.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "config.h"

namespace mrmp::server {

class Daemon {
 public:
  // Loads the configured workspaces; throws on a bad workspace file.
  explicit Daemon(DaemonConfig config);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // Serves until `stop` becomes true, then cancels what runs, publishes the
  // final statuses and returns.
  void run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mrmp::server
