#include "mrmp/core/space_time_search.h"

#include <algorithm>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace mrmp {

namespace {

struct Node {
  int f;
  int conflicts;  // with other agents' current paths: a tie-breaker only
  int g;
  int vertex;
  int parent;  // index into the node store
};

// Lowest f first; among equal f the fewest conflicts, then the later arrival
// (deeper node), then the smaller vertex id: a deterministic order.
struct NodeOrder {
  bool operator()(const std::pair<Node, int>& a, const std::pair<Node, int>& b) const {
    return std::make_tuple(a.first.f, a.first.conflicts, -a.first.g, a.first.vertex) >
           std::make_tuple(b.first.f, b.first.conflicts, -b.first.g, b.first.vertex);
  }
};

uint64_t key(int vertex, int step) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(vertex)) << 32) | static_cast<uint32_t>(step);
}

}  // namespace

std::vector<int> steps_to_goal(const Roadmap& roadmap, int goal) {
  std::vector<int> dist(static_cast<size_t>(roadmap.num_vertices()), -1);
  using Item = std::pair<int, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[static_cast<size_t>(goal)] = 0;
  open.push({0, goal});
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d != dist[static_cast<size_t>(v)]) continue;
    for (const RoadmapEdge& e : roadmap.edges(v)) {
      int& du = dist[static_cast<size_t>(e.to)];
      if (du < 0 || d + e.steps < du) {
        du = d + e.steps;
        open.push({du, e.to});
      }
    }
  }
  return dist;
}

SpaceTimeResult space_time_astar(const SpaceTimeQuery& q) {
  SpaceTimeResult result;
  const std::vector<int>& h = *q.heuristic;
  if (h[static_cast<size_t>(q.start)] < 0) return result;
  std::vector<Node> store;
  std::priority_queue<std::pair<Node, int>, std::vector<std::pair<Node, int>>, NodeOrder> open;
  // g is the step, so every path to (vertex, step) has the same g: a state is
  // pushed again only with fewer conflicts, and expanded once.
  std::unordered_map<uint64_t, int> best_conflicts;
  std::unordered_set<uint64_t> expanded;

  auto known_at_least_as_good = [&](int vertex, int g, int conflicts) {
    auto it = best_conflicts.find(key(vertex, g));
    return it != best_conflicts.end() && it->second <= conflicts;
  };
  auto push = [&](int vertex, int g, int conflicts, int parent) {
    const int hv = h[static_cast<size_t>(vertex)];
    if (hv < 0 || g > q.max_step) return;
    if (known_at_least_as_good(vertex, g, conflicts)) return;
    if (q.state_ok && !q.state_ok(vertex, g)) return;
    best_conflicts[key(vertex, g)] = conflicts;
    // Arriving at the goal before goal_hold_from means it must still move on.
    const int f = g + std::max(hv, vertex == q.goal ? std::max(0, q.goal_hold_from - g) : 0);
    Node n{f, conflicts, g, vertex, parent};
    store.push_back(n);
    open.push({n, static_cast<int>(store.size()) - 1});
  };
  auto conflicts_of = [&](int u, int v, int t0, int steps) {
    return q.conflicts ? q.conflicts(u, v, t0, steps) : 0;
  };

  push(q.start, 0, 0, -1);
  while (!open.empty()) {
    if ((result.expansions & 255) == 0 && q.stop && q.stop()) {
      result.stopped = true;
      return result;
    }
    if (result.expansions >= q.max_expansions) {
      result.stopped = true;
      return result;
    }
    const auto [node, index] = open.top();
    open.pop();
    if (!expanded.insert(key(node.vertex, node.g)).second) continue;
    ++result.expansions;
    if (node.vertex == q.goal && node.g >= q.goal_hold_from) {
      for (int i = index; i >= 0; i = store[static_cast<size_t>(i)].parent) {
        result.path.push_back(
            {store[static_cast<size_t>(i)].vertex, store[static_cast<size_t>(i)].g});
      }
      std::reverse(result.path.begin(), result.path.end());
      result.found = true;
      result.conflicts = node.conflicts;
      return result;
    }
    auto try_move = [&](int to, int steps) {
      const int g = node.g + steps;
      if (g > q.max_step || expanded.count(key(to, g)) ||
          known_at_least_as_good(to, g, node.conflicts))
        return;
      if (!q.motion_ok(node.vertex, to, node.g, steps)) return;
      push(to, g, node.conflicts + conflicts_of(node.vertex, to, node.g, steps), index);
    };
    if (q.allow_wait) try_move(node.vertex, 1);
    for (const RoadmapEdge& e : q.roadmap->edges(node.vertex)) try_move(e.to, e.steps);
  }
  return result;
}

}  // namespace mrmp
