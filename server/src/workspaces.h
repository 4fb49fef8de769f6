// The workspaces the daemon serves, each with the roadmaps kept for it
// across requests. The I/O and intake threads add and look up; a request
// holds its own shared_ptr to the state it plans on.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mrmp/dds/topics.h"
#include "mrmp/core/scenario.h"
#include "mrmp/core/team.h"

namespace mrmp::server {

// A workspace and the roadmaps kept for it across requests.
struct WorkspaceState {
  WorkspaceState(Scenario s, uint64_t rev, std::vector<std::string> model_names)
      : base(std::move(s)),
        revision(rev),
        models(std::move(model_names)),
        roadmaps(base.workspace) {}
  Scenario base;  // workspace, robot models, planner defaults
  uint64_t revision;
  std::vector<std::string> models;
  std::mutex planning;  // one request at a time plans on `roadmaps`
  RoadmapSet roadmaps;
  std::mutex info_mutex;
  std::vector<msg::RoadmapInfo> roadmap_info;  // updated after each request
};

// The roadmaps of a set as mrmp/server_status shows them.
std::vector<msg::RoadmapInfo> roadmap_info_of(const RoadmapSet& set);

// A revision (or any number) in hex, as the logs show it.
std::string hex(uint64_t v);

class Workspaces {
 public:
  // The workspace named `name`, or null.
  std::shared_ptr<WorkspaceState> find(const std::string& name) const;
  // Whether the daemon serves revision `revision` of `name` already.
  bool has_revision(const std::string& name, uint64_t revision) const;
  bool contains(const std::string& name) const;
  // False when `name` is new and `max` workspaces are served already.
  bool has_room_for(const std::string& name, int max) const;
  // Serves `state` under its workspace's name, in place of the revision
  // served before; logs which it did.
  void put(std::shared_ptr<WorkspaceState> state, const std::string& origin);
  // A workspace's planner defaults, for the requests of auto mode.
  std::optional<PlannerOptions> planner_defaults(const std::string& name) const;
  size_t size() const;
  // Calls `publish` with the first 64 workspaces, each with its first 64
  // models and 256 roadmaps (what mrmp/server_status has room for), while
  // no workspace can be added: server statuses go out in the order of the
  // workspaces they show, so the last one shows the last workspace added.
  void publish_info(const std::function<void(std::vector<msg::WorkspaceInfo>)>& publish) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<WorkspaceState>> map_;
};

}  // namespace mrmp::server
