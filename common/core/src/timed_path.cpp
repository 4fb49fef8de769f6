#include "mrmp/core/timed_path.h"

namespace mrmp {

std::vector<Config> sample_path(const Prm& prm, const std::vector<TimedState>& path, int substeps) {
  const Roadmap& rm = prm.roadmap();
  std::vector<Config> out;
  out.push_back(rm.vertex(path.front().vertex));
  for (size_t i = 1; i < path.size(); ++i) {
    const Config& a = rm.vertex(path[i - 1].vertex);
    const Config& b = rm.vertex(path[i].vertex);
    const long n = static_cast<long>(path[i].step - path[i - 1].step) * substeps;
    for (long k = 1; k <= n; ++k) {
      out.push_back(prm.model().interpolate(a, b, static_cast<double>(k) / static_cast<double>(n)));
    }
  }
  return out;
}

std::vector<int> walk_of(const std::vector<TimedState>& path) {
  std::vector<int> walk;
  walk.reserve(path.size());
  for (const TimedState& s : path) walk.push_back(s.vertex);
  return walk;
}

AgentPath to_agent_path(const std::string& id, const Prm& prm, const std::vector<TimedState>& path,
                        double time_step) {
  AgentPath ap;
  ap.id = id;
  for (const TimedState& s : path)
    ap.waypoints.push_back({s.step * time_step, prm.roadmap().vertex(s.vertex)});
  return ap;
}

}  // namespace mrmp
