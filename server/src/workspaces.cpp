#include "workspaces.h"

#include <spdlog/spdlog.h>

#include <sstream>

namespace mrmp::server {

std::vector<msg::RoadmapInfo> roadmap_info_of(const RoadmapSet& set) {
  std::vector<msg::RoadmapInfo> info;
  for (const auto& [key, prm] : set.roadmaps()) {
    info.push_back(msg::RoadmapInfo{key, prm->roadmap().num_vertices(), prm->roadmap().num_edges(),
                                    prm->roadmap().num_components()});
  }
  return info;
}

std::string hex(uint64_t v) {
  std::ostringstream s;
  s << std::hex << v;
  return s.str();
}

std::shared_ptr<WorkspaceState> Workspaces::find(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = map_.find(name);
  return it == map_.end() ? nullptr : it->second;
}

bool Workspaces::has_revision(const std::string& name, uint64_t revision) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = map_.find(name);
  return it != map_.end() && it->second->revision == revision;
}

bool Workspaces::contains(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return map_.count(name) > 0;
}

bool Workspaces::has_room_for(const std::string& name, int max) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return map_.count(name) || static_cast<int>(map_.size()) < max;
}

void Workspaces::put(std::shared_ptr<WorkspaceState> state, const std::string& origin) {
  const std::string name = state->base.workspace.name;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = map_.find(name);
  if (it != map_.end()) {
    spdlog::info("workspace '{}': revision {} replaces {} ({}); stored roadmaps are revalidated",
                 name, hex(state->revision), hex(it->second->revision), origin);
  } else {
    spdlog::info("workspace '{}': revision {} added ({}), {} robot models", name,
                 hex(state->revision), origin, state->models.size());
  }
  map_[name] = std::move(state);
}

std::optional<PlannerOptions> Workspaces::planner_defaults(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = map_.find(name);
  if (it == map_.end()) return std::nullopt;
  return it->second->base.planner;
}

size_t Workspaces::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return map_.size();
}

void Workspaces::publish_info(
    const std::function<void(std::vector<msg::WorkspaceInfo>)>& publish) const {
  std::vector<msg::WorkspaceInfo> out;
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [name, ws] : map_) {
    if (out.size() == 64) break;
    msg::WorkspaceInfo w;
    w.name = name;
    w.revision = ws->revision;
    w.models = ws->models;
    if (w.models.size() > 64) w.models.resize(64);
    std::lock_guard<std::mutex> info(ws->info_mutex);
    w.roadmaps = ws->roadmap_info;
    if (w.roadmaps.size() > 256) w.roadmaps.resize(256);
    out.push_back(std::move(w));
  }
  publish(std::move(out));
}

}  // namespace mrmp::server
