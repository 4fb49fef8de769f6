// The low level's per-query caches of the agents' bounds and placements.
#include "environment.h"

namespace mrmp::cbs_mp_detail {

const std::vector<Aabb>& RoadmapEnvironment::vertex_boxes(size_t agent) {
  std::vector<Aabb>& b = boxes_[agent];
  const TeamAgent& ta = team_.agents()[agent];
  const Roadmap& rm = ta.prm->roadmap();
  std::vector<Transform> tf;
  while (static_cast<int>(b.size()) < rm.num_vertices()) {
    b.push_back(robot_aabb(*ta.robot, rm.vertex(static_cast<int>(b.size())), &tf));
  }
  return b;
}

const PlacedRobot& RoadmapEnvironment::vertex_placed(size_t agent, int u) {
  std::vector<std::optional<PlacedRobot>>& p = placed_[agent];
  const TeamAgent& ta = team_.agents()[agent];
  p.resize(static_cast<size_t>(ta.prm->roadmap().num_vertices()));
  std::optional<PlacedRobot>& at = p[static_cast<size_t>(u)];
  if (!at) at = place(*ta.robot, ta.prm->roadmap().vertex(u));
  return *at;
}

const PlacedRobot& RoadmapEnvironment::motion_placed(size_t agent, int u, int v, int k, int steps) {
  if (u == v) return vertex_placed(agent, u);
  const TeamAgent& ta = team_.agents()[agent];
  const Roadmap& rm = ta.prm->roadmap();
  auto make = [&] {
    return place(*ta.robot, ta.robot->model().interpolate(rm.vertex(u), rm.vertex(v),
                                                          static_cast<double>(k) / steps));
  };
  if (u >= (1 << 24) || v >= (1 << 24) || k >= (1 << 16) || placed_entries_ >= kPlacedBudget) {
    thread_local PlacedRobot scratch;
    scratch = make();
    return scratch;
  }
  const uint64_t key = (static_cast<uint64_t>(u) << 40) | (static_cast<uint64_t>(v) << 16) |
                       static_cast<uint64_t>(k);
  auto& cache = motion_placed_[agent];
  auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  ++placed_entries_;
  return cache.emplace(key, make()).first->second;
}

}  // namespace mrmp::cbs_mp_detail
