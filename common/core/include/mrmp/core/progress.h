// A running request's live counters.
#pragma once

#include <atomic>

namespace mrmp {

// Live counters of a running request, written by the planner and read by
// another thread (the daemon publishes them as request progress).
struct Progress {
  std::atomic<long> conflict_tree_nodes{0};
  std::atomic<long> roadmap_vertices{0};  // sum over the team's roadmaps
  std::atomic<int> roadmap_growths{0};
  std::atomic<double> best_cost{0.0};  // 0 until a plan is known
  std::atomic<double> lower_bound{0.0};
};

}  // namespace mrmp
