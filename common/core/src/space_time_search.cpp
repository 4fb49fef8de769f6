#include "mrmp/core/space_time_search.h"

#include <algorithm>
#include <climits>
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
  // Focal search: false while `conflicts` is only the parent's count (a lower
  // bound), before the motion from the parent has been counted.
  bool counted = true;
  bool removed = false;  // focal search: no longer open
  // Focal search: false while the motion from the parent has not been
  // checked against the constraints (motion_ok) yet.
  bool checked = true;
};

// Lowest f first; among equal f the fewest conflicts, then the later arrival
// (deeper node), then the smaller vertex id: a deterministic order.
struct NodeOrder {
  bool operator()(const std::pair<Node, int>& a, const std::pair<Node, int>& b) const {
    return std::make_tuple(a.first.f, a.first.conflicts, -a.first.g, a.first.vertex) >
           std::make_tuple(b.first.f, b.first.conflicts, -b.first.g, b.first.vertex);
  }
};

// The earliest step at which a walk through (vertex, g) can come to rest at
// the goal (h is admissible; at the goal, not before goal_hold_from), or -1
// where the goal is unreachable. A state from which this is later than
// max_step leads to no walk the search may return, so it is never pushed, and
// its motion never checked.
int earliest_arrival(const SpaceTimeQuery& q, int vertex, int g) {
  const int hv = (*q.heuristic)[static_cast<size_t>(vertex)];
  if (hv < 0) return -1;
  return g + std::max(hv, vertex == q.goal ? std::max(0, q.goal_hold_from - g) : 0);
}

// The walk ending at store[index], into `result`.
void found_at(const std::vector<Node>& store, int index, SpaceTimeResult* result) {
  for (int i = index; i >= 0; i = store[static_cast<size_t>(i)].parent) {
    result->path.push_back({store[static_cast<size_t>(i)].vertex, store[static_cast<size_t>(i)].g});
  }
  std::reverse(result->path.begin(), result->path.end());
  result->found = true;
  result->conflicts = store[static_cast<size_t>(index)].conflicts;
}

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

namespace {

// The focal search (w > 1). OPEN holds every generated state by (f, ...);
// FOCAL those with f <= w * (smallest f in OPEN), by fewest conflicts. f is
// made non-decreasing along a walk (a child's f is at least its parent's,
// still a lower bound as every walk through the child passes its parent), so
// the smallest open f never falls and FOCAL only ever gains states from OPEN.
//
// Conflicts are counted lazily: a state enters with its parent's count, a
// lower bound of its own, and its motion is counted when it first leaves
// FOCAL; if that raises the count, it goes back in. A state is expanded only
// once counted, with no other in FOCAL below its count, as if every state
// had been counted on entry; most never leave FOCAL, and counting is the
// search's most expensive step.
//
// With a conflict count, motions are checked against the constraints
// (motion_ok) lazily as well: a state enters unchecked, and is checked when
// it first reaches the top of FOCAL or holds the smallest open f; one that
// fails is dropped there. The search expands the same states in the same
// order as if every motion had been checked before its state entered (the
// states that fail would never have been there, and each heap's order among
// the others is the same), while most generated states, never reaching
// either top, are never checked.
// Stays long: its heaps, state table and lazy checks share one loop whose order is the answer.
SpaceTimeResult focal_search(const SpaceTimeQuery& q) {
  SpaceTimeResult result;
  const std::vector<int>& h = *q.heuristic;
  if (h[static_cast<size_t>(q.start)] < 0) return result;
  std::vector<Node> store;
  // OPEN is two binary heaps by f: `all` (every state pushed, for the
  // smallest open f) and `pending` (those pushed above the bound, to move
  // into FOCAL when it rises); FOCAL a heap by fewest conflicts. States that
  // left OPEN (Node::removed) or were expanded stay in the heaps until they
  // reach the top, and are skipped there: the states each heap offers, and so
  // the search's choices, are those of ordered sets erased eagerly.
  using FKey = std::pair<int, int>;                      // f, index
  using FocalKey = std::tuple<int, int, int, int, int>;  // conflicts, f, -g, vertex, index
  std::priority_queue<FKey, std::vector<FKey>, std::greater<FKey>> all, pending;
  std::priority_queue<FocalKey, std::vector<FocalKey>, std::greater<FocalKey>> focal;
  // Per state: whether it was expanded, and the fewest conflicts of a counted
  // copy (a copy whose count, or lower bound, is no smaller cannot do better,
  // and is dropped).
  struct StateInfo {
    int best_conflicts = INT_MAX;
    bool expanded = false;
  };
  std::unordered_map<uint64_t, StateInfo> states;
  long bound = -1;  // FOCAL holds the open states with f <= bound

  auto focal_key = [](const Node& n, int i) {
    return FocalKey{n.conflicts, n.f, -n.g, n.vertex, i};
  };
  auto is_expanded = [&](int vertex, int g) {
    auto it = states.find(key(vertex, g));
    return it != states.end() && it->second.expanded;
  };
  auto known_at_least_as_good = [&](int vertex, int g, int conflicts) {
    auto it = states.find(key(vertex, g));
    return it != states.end() && it->second.best_conflicts <= conflicts;
  };
  // A state is pushed counted and checked, or (with lazy checks) neither.
  auto push = [&](int vertex, int g, int conflicts, int parent, int parent_f, bool counted) {
    const int hv = h[static_cast<size_t>(vertex)];
    if (hv < 0 || g > q.max_step) return;
    if (known_at_least_as_good(vertex, g, conflicts)) return;
    if (q.state_ok && !q.state_ok(vertex, g)) return;
    if (counted) states[key(vertex, g)].best_conflicts = conflicts;
    const int f = std::max(
        parent_f, g + std::max(hv, vertex == q.goal ? std::max(0, q.goal_hold_from - g) : 0));
    Node n{f, conflicts, g, vertex, parent, counted};
    n.checked = counted;
    store.push_back(n);
    const int index = static_cast<int>(store.size()) - 1;
    all.push({f, index});
    if (f <= bound) {
      focal.push(focal_key(n, index));
    } else {
      pending.push({f, index});
    }
  };
  auto conflicts_of = [&](int u, int v, int t0, int steps) {
    return q.conflicts ? q.conflicts(u, v, t0, steps) : 0;
  };
  // With a conflict count, states are pushed uncounted and unchecked.
  const bool lazy_checks = static_cast<bool>(q.conflicts);
  auto motion_valid = [&](int index) {
    Node& n = store[static_cast<size_t>(index)];
    if (n.checked) return true;
    n.checked = true;
    const Node& parent = store[static_cast<size_t>(n.parent)];
    return q.motion_ok(parent.vertex, n.vertex, parent.g, n.g - parent.g);
  };

  push(q.start, 0, 0, -1, 0, true);
  for (;;) {
    // The smallest f of a state still open, not expanded, and whose motion
    // obeys the constraints.
    while (!all.empty()) {
      const int i = all.top().second;
      Node& n = store[static_cast<size_t>(i)];
      if (!n.removed && !is_expanded(n.vertex, n.g) && motion_valid(i)) break;
      n.removed = true;
      all.pop();
    }
    if (all.empty()) break;
    if ((result.expansions & 255) == 0 && q.stop && q.stop()) {
      result.stopped = true;
      return result;
    }
    if (result.expansions >= q.max_expansions) {
      result.stopped = true;
      return result;
    }
    const int f_min = all.top().first;
    const auto new_bound = static_cast<long>(q.suboptimality * f_min + 1e-9);
    if (new_bound > bound) {
      while (!pending.empty() && pending.top().first <= new_bound) {
        const int i = pending.top().second;
        pending.pop();
        if (!store[static_cast<size_t>(i)].removed) {
          focal.push(focal_key(store[static_cast<size_t>(i)], i));
        }
      }
      bound = new_bound;
    }
    while (store[static_cast<size_t>(std::get<4>(focal.top()))].removed) focal.pop();
    const int index = std::get<4>(focal.top());
    Node& entry = store[static_cast<size_t>(index)];
    if (!entry.counted && (is_expanded(entry.vertex, entry.g) ||
                           known_at_least_as_good(entry.vertex, entry.g, entry.conflicts))) {
      focal.pop();  // done, or a counted copy is at least as good
      entry.removed = true;
      continue;
    }
    if (!motion_valid(index)) {
      focal.pop();
      entry.removed = true;
      continue;
    }
    if (!entry.counted) {
      const Node& parent = store[static_cast<size_t>(entry.parent)];
      const int counted = parent.conflicts +
                          conflicts_of(parent.vertex, entry.vertex, parent.g, entry.g - parent.g);
      entry.counted = true;
      int& best = states[key(entry.vertex, entry.g)].best_conflicts;
      best = std::min(best, counted);
      if (counted > entry.conflicts) {
        focal.pop();
        entry.conflicts = counted;
        focal.push(focal_key(entry, index));
        continue;
      }
    }
    focal.pop();
    entry.removed = true;
    const Node node = entry;
    StateInfo& info = states[key(node.vertex, node.g)];
    if (info.expanded) continue;
    info.expanded = true;
    ++result.expansions;
    if (node.vertex == q.goal && node.g >= q.goal_hold_from) {
      found_at(store, index, &result);
      result.lower_bound = std::min(f_min, node.g);
      return result;
    }
    auto try_move = [&](int to, int steps) {
      const int g = node.g + steps;
      const int arrival = earliest_arrival(q, to, g);
      if (arrival < 0 || arrival > q.max_step) return;
      auto it = states.find(key(to, g));
      if (it != states.end() &&
          (it->second.expanded || it->second.best_conflicts <= node.conflicts))
        return;
      if (!lazy_checks && !q.motion_ok(node.vertex, to, node.g, steps)) return;
      push(to, g, node.conflicts, index, node.f, !lazy_checks);
    };
    if (q.allow_wait) try_move(node.vertex, 1);
    for (const RoadmapEdge& e : q.roadmap->edges(node.vertex)) try_move(e.to, e.steps);
  }
  return result;
}

}  // namespace

SpaceTimeResult space_time_astar(const SpaceTimeQuery& q) {
  if (q.suboptimality > 1.0) return focal_search(q);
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
    // Not a structured binding: lambdas capture those only from C++20 (clang refuses).
    const Node node = open.top().first;
    const int index = open.top().second;
    open.pop();
    if (!expanded.insert(key(node.vertex, node.g)).second) continue;
    ++result.expansions;
    if (node.vertex == q.goal && node.g >= q.goal_hold_from) {
      found_at(store, index, &result);
      result.lower_bound = node.g;
      return result;
    }
    auto try_move = [&](int to, int steps) {
      const int g = node.g + steps;
      const int arrival = earliest_arrival(q, to, g);
      if (arrival < 0 || arrival > q.max_step || expanded.count(key(to, g)) ||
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
