#include "mrmp/bench/grid_mapf.h"

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_set>

namespace mrmp {

int GridMap::neighbours(int c, int out[4]) const {
  const int x = c % width;
  const int y = c / width;
  int n = 0;
  if (x > 0 && free(c - 1)) out[n++] = c - 1;
  if (x + 1 < width && free(c + 1)) out[n++] = c + 1;
  if (y > 0 && free(c - width)) out[n++] = c - width;
  if (y + 1 < height && free(c + width)) out[n++] = c + width;
  return n;
}

long grid_arrival(const GridPath& path) {
  if (path.empty()) return 0;
  long t = static_cast<long>(path.size()) - 1;
  while (t > 0 && path[static_cast<size_t>(t - 1)] == path.back()) --t;
  return t;
}

// --- The independent check -------------------------------------------------

namespace {

// Where the agent is at step t: the path's cell, or its last cell after it ends.
int cell_at(const GridPath& p, long t) {
  return t < static_cast<long>(p.size()) ? p[static_cast<size_t>(t)] : p.back();
}

std::string xy(const GridMap& m, int c) {
  std::ostringstream s;
  s << "(" << c % m.width << "," << c / m.width << ")";
  return s.str();
}

}  // namespace

std::optional<std::string> check_mapf_solution(const MapfProblem& problem,
                                               const std::vector<GridPath>& paths) {
  const GridMap& m = *problem.map;
  const size_t n = problem.starts.size();
  if (paths.size() != n || problem.goals.size() != n) return std::string("wrong number of paths");
  long horizon = 0;
  for (size_t a = 0; a < n; ++a) {
    const GridPath& p = paths[a];
    const std::string who = "agent " + std::to_string(a);
    if (p.empty()) return who + ": empty path";
    if (p.front() != problem.starts[a]) return who + ": does not start at its start";
    if (p.back() != problem.goals[a]) return who + ": does not end at its goal";
    for (size_t t = 0; t < p.size(); ++t) {
      const int c = p[t];
      if (c < 0 || c >= m.cells()) return who + ": off the map at step " + std::to_string(t);
      if (m.blocked[static_cast<size_t>(c)] != 0) {
        return who + ": in an obstacle " + xy(m, c) + " at step " + std::to_string(t);
      }
      if (t > 0) {
        const int dx = std::abs(c % m.width - p[t - 1] % m.width);
        const int dy = std::abs(c / m.width - p[t - 1] / m.width);
        if (dx + dy > 1) return who + ": jumps at step " + std::to_string(t);
      }
    }
    horizon = std::max(horizon, static_cast<long>(p.size()));
  }
  for (long t = 0; t <= horizon; ++t) {
    for (size_t a = 0; a < n; ++a) {
      for (size_t b = a + 1; b < n; ++b) {
        const int a0 = cell_at(paths[a], t);
        const int b0 = cell_at(paths[b], t);
        if (a0 == b0) {
          return "vertex conflict: agents " + std::to_string(a) + " and " + std::to_string(b) +
                 " at " + xy(m, a0) + " at step " + std::to_string(t);
        }
        const int a1 = cell_at(paths[a], t + 1);
        const int b1 = cell_at(paths[b], t + 1);
        if (a0 == b1 && a1 == b0 && a0 != a1) {
          return "swap conflict: agents " + std::to_string(a) + " and " + std::to_string(b) +
                 " between steps " + std::to_string(t) + " and " + std::to_string(t + 1);
        }
      }
    }
  }
  return std::nullopt;
}

long mapf_sum_of_costs(const std::vector<GridPath>& paths) {
  long soc = 0;
  for (const GridPath& p : paths) {
    // The last step at which the agent is not at its final cell, plus one.
    long last_away = -1;
    for (size_t t = 0; t < p.size(); ++t) {
      if (p[t] != p.back()) last_away = static_cast<long>(t);
    }
    soc += last_away + 1;
  }
  return soc;
}

// --- The environment --------------------------------------------------------

GridMapfEnv::GridMapfEnv(const MapfProblem& problem, const GridMapfOptions& options,
                         std::chrono::steady_clock::time_point deadline)
    : problem_(problem), options_(options), deadline_(deadline) {}

bool GridMapfEnv::stop() const {
  if (stopped_) return true;
  if ((++stop_counter_ & 63) == 0 && std::chrono::steady_clock::now() >= deadline_) {
    stopped_ = true;
  }
  return stopped_;
}

const std::vector<int>& GridMapfEnv::distances_to(int goal) {
  auto it = distances_.find(goal);
  if (it != distances_.end()) return it->second;
  const GridMap& m = *problem_.map;
  std::vector<int> d(static_cast<size_t>(m.cells()), -1);
  std::vector<int> queue{goal};
  d[static_cast<size_t>(goal)] = 0;
  for (size_t head = 0; head < queue.size(); ++head) {
    const int c = queue[head];
    int nb[4];
    const int k = m.neighbours(c, nb);
    for (int i = 0; i < k; ++i) {
      if (d[static_cast<size_t>(nb[i])] < 0) {
        d[static_cast<size_t>(nb[i])] = d[static_cast<size_t>(c)] + 1;
        queue.push_back(nb[i]);
      }
    }
  }
  return distances_.emplace(goal, std::move(d)).first->second;
}

namespace {

struct Timer {
  explicit Timer(double* acc) : acc_(acc), t0_(std::chrono::steady_clock::now()) {}
  ~Timer() {
    *acc_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  Timer(const Timer&) = delete;
  Timer& operator=(const Timer&) = delete;
  double* acc_;
  std::chrono::steady_clock::time_point t0_;
};

// The constraints of one agent, as lookup sets.
struct ConstraintSet {
  std::unordered_set<long> vertex;  // step * cells + cell
  std::unordered_set<long> edge;    // (step * cells + cell) * 4 + direction
  int last_step = -1;               // latest step any constraint names
  int goal_free_from = 0;           // earliest arrival with no vertex constraint at the goal after

  ConstraintSet(const std::vector<GridConstraint>& cs, int cells, int width, int goal) {
    for (const GridConstraint& c : cs) {
      last_step = std::max(last_step, c.step + (c.to >= 0 ? 1 : 0));
      if (c.to < 0) {
        vertex.insert(static_cast<long>(c.step) * cells + c.cell);
        if (c.cell == goal) goal_free_from = std::max(goal_free_from, c.step + 1);
      } else {
        edge.insert(key(c.step, c.cell, c.to, cells, width));
      }
    }
  }
  static long key(int step, int from, int to, int cells, int width) {
    const int d = to == from + 1 ? 0 : to == from - 1 ? 1 : to == from + width ? 2 : 3;
    return (static_cast<long>(step) * cells + from) * 4 + d;
  }
  bool vertex_ok(int cell, int step, int cells) const {
    return vertex.empty() || vertex.count(static_cast<long>(step) * cells + cell) == 0;
  }
  bool edge_ok(int from, int to, int step, int cells, int width) const {
    return from == to || edge.empty() || edge.count(key(step, from, to, cells, width)) == 0;
  }
};

// The other agents' current paths, for the low level's tie-break.
class ConflictTable {
 public:
  ConflictTable(const std::vector<GridPath>& paths, size_t self, int cells)
      : cells_(cells), hold_from_(static_cast<size_t>(cells), std::numeric_limits<int>::max()) {
    for (size_t a = 0; a < paths.size(); ++a) {
      if (a == self || paths[a].empty()) continue;
      const GridPath& p = paths[a];
      horizon_ = std::max(horizon_, static_cast<int>(p.size()));
      int& h = hold_from_[static_cast<size_t>(p.back())];
      h = std::min(h, static_cast<int>(grid_arrival(p)));
    }
    occupant_.assign(static_cast<size_t>(horizon_) * static_cast<size_t>(cells), -1);
    count_.assign(occupant_.size(), 0);
    for (size_t a = 0; a < paths.size(); ++a) {
      if (a == self || paths[a].empty()) continue;
      const GridPath& p = paths[a];
      const int arrival = static_cast<int>(grid_arrival(p));
      for (int t = 0; t < arrival; ++t) {
        const size_t k = static_cast<size_t>(t) * static_cast<size_t>(cells) +
                         static_cast<size_t>(p[static_cast<size_t>(t)]);
        occupant_[k] = static_cast<int>(a);
        ++count_[k];
      }
    }
    paths_ = &paths;
  }
  // Conflicts of the move from -> to between t and t + 1.
  int move(int from, int to, int t) const {
    int n = at(to, t + 1);
    if (from != to && t < horizon_) {
      const int b =
          occupant_[static_cast<size_t>(t) * static_cast<size_t>(cells_) + static_cast<size_t>(to)];
      if (b >= 0 && cell_at((*paths_)[static_cast<size_t>(b)], t + 1) == from) ++n;
    }
    return n;
  }
  // Agents passing `cell` after step t (conflicts of holding the goal from t).
  int after(int cell, int t) const {
    int n = 0;
    for (int s = t + 1; s < horizon_; ++s) {
      n += count_[static_cast<size_t>(s) * static_cast<size_t>(cells_) + static_cast<size_t>(cell)];
    }
    if (hold_from_[static_cast<size_t>(cell)] != std::numeric_limits<int>::max()) ++n;
    return n;
  }

 private:
  int at(int cell, int t) const {
    int n = hold_from_[static_cast<size_t>(cell)] <= t ? 1 : 0;
    if (t < horizon_) {
      n += count_[static_cast<size_t>(t) * static_cast<size_t>(cells_) + static_cast<size_t>(cell)];
    }
    return n;
  }
  int cells_;
  int horizon_ = 0;
  std::vector<int> hold_from_;
  std::vector<int> occupant_;
  std::vector<int> count_;
  const std::vector<GridPath>* paths_ = nullptr;
};

}  // namespace

bool GridMapfEnv::low_level(size_t agent, const std::vector<Constraint>& constraints,
                            const std::vector<Path>& paths, Path* path) {
  Timer timer(&stats_.low_level_s);
  ++stats_.low_level_calls;
  const GridMap& m = *problem_.map;
  const int cells = m.cells();
  const int start = problem_.starts[agent];
  const int goal = problem_.goals[agent];
  const std::vector<int>& dist = distances_to(goal);
  if (dist[static_cast<size_t>(start)] < 0) return false;
  const ConstraintSet cs(constraints, cells, m.width, goal);
  if (!cs.vertex_ok(start, 0, cells)) return false;
  const ConflictTable cat(paths, agent, cells);
  // After the last constraint the agent can walk straight to the goal, so an
  // earliest arrival is never later than this.
  int reachable = 0;
  for (int d : dist) reachable += d >= 0 ? 1 : 0;
  const int horizon = cs.last_step + 1 + reachable;

  const size_t need = static_cast<size_t>(horizon + 1) * static_cast<size_t>(cells);
  if (stamp_.size() < need) {
    stamp_.assign(need, 0);
    best_conflicts_.assign(need, 0);
    parent_.assign(need, -1);
    generation_ = 0;
  }
  if (++generation_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  // (f, conflicts, -step, state, terminal): lowest f, then fewest conflicts, then deepest.
  using Entry = std::tuple<int, int, int, long, bool>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  auto push = [&](int cell, int t, int conflicts, long from) {
    const long s = static_cast<long>(t) * cells + cell;
    const size_t si = static_cast<size_t>(s);
    if (stamp_[si] == generation_ && best_conflicts_[si] <= conflicts) return;
    stamp_[si] = generation_;
    best_conflicts_[si] = conflicts;
    parent_[si] = static_cast<int>(from);
    open.emplace(t + dist[static_cast<size_t>(cell)], conflicts, -t, s, false);
    if (cell == goal && t >= cs.goal_free_from) {
      open.emplace(t, conflicts + cat.after(cell, t), -t, s, true);
    }
  };
  push(start, 0, 0, -1);
  long expansions = 0;
  bool found = false;
  long found_state = -1;
  while (!open.empty()) {
    const auto [f, conflicts, neg_t, s, terminal] = open.top();
    open.pop();
    const int t = -neg_t;
    const int cell = static_cast<int>(s % cells);
    if (terminal) {
      found = true;
      found_state = s;
      break;
    }
    if (best_conflicts_[static_cast<size_t>(s)] != conflicts) continue;  // stale
    (void)f;
    if ((++expansions & 1023) == 0 && stop()) break;
    if (t >= horizon) continue;
    int nb[5];
    int k = m.neighbours(cell, nb);
    nb[k++] = cell;
    for (int i = 0; i < k; ++i) {
      const int to = nb[i];
      if (dist[static_cast<size_t>(to)] < 0) continue;
      if (!cs.vertex_ok(to, t + 1, cells) || !cs.edge_ok(cell, to, t, cells, m.width)) continue;
      push(to, t + 1, conflicts + cat.move(cell, to, t), s);
    }
  }
  stats_.low_level_expansions += expansions;
  if (!found) return false;
  path->clear();
  for (long s = found_state; s >= 0; s = parent_[static_cast<size_t>(s)]) {
    path->push_back(static_cast<int>(s % cells));
  }
  std::reverse(path->begin(), path->end());
  return true;
}

std::vector<GridConflict> GridMapfEnv::all_conflicts(const std::vector<Path>& paths) const {
  const int cells = problem_.map->cells();
  const size_t n = paths.size();
  long horizon = 0;
  for (const Path& p : paths) horizon = std::max(horizon, static_cast<long>(p.size()));
  std::vector<GridConflict> out;
  std::vector<int> owner(static_cast<size_t>(cells), -1);
  for (long t = 0; t < horizon; ++t) {
    for (size_t a = 0; a < n; ++a) {
      const int c = cell_at(paths[a], t);
      int& o = owner[static_cast<size_t>(c)];
      if (o >= 0) {
        out.push_back({static_cast<size_t>(o), a, static_cast<int>(t), c, -1});
      } else {
        o = static_cast<int>(a);
      }
    }
    // Swaps between t and t + 1: b is where a goes, and goes where a was.
    for (size_t a = 0; a < n; ++a) {
      const int from = cell_at(paths[a], t);
      const int to = cell_at(paths[a], t + 1);
      if (from == to) continue;
      const int b = owner[static_cast<size_t>(to)];
      if (b < 0 || static_cast<size_t>(b) <= a) continue;
      if (cell_at(paths[static_cast<size_t>(b)], t + 1) == from) {
        out.push_back({a, static_cast<size_t>(b), static_cast<int>(t), from, to});
      }
    }
    for (size_t a = 0; a < n; ++a) owner[static_cast<size_t>(cell_at(paths[a], t))] = -1;
  }
  return out;
}

std::optional<GridConflict> GridMapfEnv::first_conflict(const std::vector<Path>& paths,
                                                        long* num_conflicts) {
  Timer timer(&stats_.conflicts_s);
  const std::vector<GridConflict> all = all_conflicts(paths);
  std::set<std::pair<size_t, size_t>> pairs;
  for (const GridConflict& c : all) pairs.insert({c.a, c.b});
  *num_conflicts = static_cast<long>(pairs.size());
  if (all.empty()) return std::nullopt;
  return all.front();  // found in step order
}

size_t GridMapfEnv::MddKeyHash::operator()(const MddKey& k) const {
  size_t h = std::hash<size_t>()(k.agent);
  for (const GridConstraint& c : k.constraints) {
    const size_t x = (static_cast<size_t>(c.step) * 1000003u) ^
                     (static_cast<size_t>(c.cell) * 7919u) ^ static_cast<size_t>(c.to + 1);
    h ^= x + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  }
  return h;
}

// The cells through which every path of the agent's cost under its
// constraints passes, per step: forward reachability from the start, then
// backward from the goal at the arrival step.
const GridMapfEnv::Mdd& GridMapfEnv::mdd(size_t agent, const std::vector<Constraint>& constraints,
                                         const Path& path) {
  MddKey key{agent, constraints};
  auto it = mdds_.find(key);
  if (it != mdds_.end()) return it->second;
  ++stats_.mdds_built;
  const GridMap& m = *problem_.map;
  const int cells = m.cells();
  const int goal = problem_.goals[agent];
  const std::vector<int>& dist = distances_to(goal);
  const ConstraintSet cs(constraints, cells, m.width, goal);
  const int arrival = static_cast<int>(grid_arrival(path));
  std::vector<std::vector<int>> layer(static_cast<size_t>(arrival) + 1);
  std::vector<int> mark(static_cast<size_t>(cells), -1);
  layer[0] = {problem_.starts[agent]};
  for (int t = 0; t < arrival; ++t) {
    for (int c : layer[static_cast<size_t>(t)]) {
      int nb[5];
      int k = m.neighbours(c, nb);
      nb[k++] = c;
      for (int i = 0; i < k; ++i) {
        const int to = nb[i];
        if (mark[static_cast<size_t>(to)] == t + 1) continue;
        if (dist[static_cast<size_t>(to)] < 0 || dist[static_cast<size_t>(to)] > arrival - t - 1) {
          continue;
        }
        if (!cs.vertex_ok(to, t + 1, cells) || !cs.edge_ok(c, to, t, cells, m.width)) continue;
        mark[static_cast<size_t>(to)] = t + 1;
        layer[static_cast<size_t>(t) + 1].push_back(to);
      }
    }
  }
  Mdd out;
  out.single.assign(static_cast<size_t>(arrival) + 1, -1);
  // Backward: keep the cells of layer t with a valid move into kept cells of layer t + 1.
  std::vector<uint8_t> next(static_cast<size_t>(cells), 0);
  next[static_cast<size_t>(goal)] = 1;
  out.single[static_cast<size_t>(arrival)] = goal;
  out.layers.assign(static_cast<size_t>(arrival) + 1, {});
  out.layers[static_cast<size_t>(arrival)] = {goal};
  for (int t = arrival - 1; t >= 0; --t) {
    std::vector<int> kept;
    for (int c : layer[static_cast<size_t>(t)]) {
      int nb[5];
      int k = m.neighbours(c, nb);
      nb[k++] = c;
      for (int i = 0; i < k; ++i) {
        if (next[static_cast<size_t>(nb[i])] != 0 && cs.edge_ok(c, nb[i], t, cells, m.width)) {
          kept.push_back(c);
          break;
        }
      }
    }
    for (int c : layer[static_cast<size_t>(t) + 1]) next[static_cast<size_t>(c)] = 0;
    for (int c : kept) next[static_cast<size_t>(c)] = 1;
    if (kept.size() == 1) out.single[static_cast<size_t>(t)] = kept.front();
    out.layers[static_cast<size_t>(t)] = kept;
  }
  return mdds_.emplace(std::move(key), std::move(out)).first->second;
}

namespace {

// Is the agent, at its cost, forced through the conflict? `single` is its MDD.
bool forced(const std::vector<int>& single, int step, int cell, int to) {
  const int arrival = static_cast<int>(single.size()) - 1;
  auto at = [&](int t) { return t >= arrival ? single.back() : single[static_cast<size_t>(t)]; };
  if (to < 0) return at(step) == cell;
  return at(step) == cell && at(step + 1) == to;
}

// Does the graph have a vertex cover of at most k vertices? Branches on an
// edge's endpoints; `budget` bounds the work (false with budget < 0 = unknown).
bool cover_within(std::vector<std::pair<int, int>> edges, int k, long* budget) {
  if (edges.empty()) return true;
  if (k == 0 || --*budget < 0) return false;
  const auto [u, v] = edges.front();
  for (int pick : {u, v}) {
    std::vector<std::pair<int, int>> rest;
    for (const auto& e : edges) {
      if (e.first != pick && e.second != pick) rest.push_back(e);
    }
    if (cover_within(std::move(rest), k - 1, budget)) return true;
    if (*budget < 0) return false;
  }
  return false;
}

// A lower bound on the minimum vertex cover, exact unless the search runs out of budget.
long min_vertex_cover(const std::vector<std::pair<int, int>>& edges) {
  // A maximal matching's size is a lower bound.
  std::set<int> used;
  long k = 0;
  for (const auto& [u, v] : edges) {
    if (used.count(u) == 0 && used.count(v) == 0) {
      used.insert(u);
      used.insert(v);
      ++k;
    }
  }
  long budget = 20000;
  while (!cover_within(edges, static_cast<int>(k), &budget)) {
    if (budget < 0) return k;  // no cover of k was found and none ruled out: k is proven
    ++k;
  }
  return k;
}

}  // namespace

// Whether no pair of paths, one from each MDD, is free of conflicts between
// the two: a search over joint (cell of a, cell of b) states per step. Either
// agent stays at its goal after its arrival.
bool GridMapfEnv::dependent(size_t a, const Mdd& ma, const std::vector<Constraint>& ca, size_t b,
                            const Mdd& mb, const std::vector<Constraint>& cb) {
  auto it = dependent_.find({&ma, &mb});
  if (it != dependent_.end()) return it->second;
  ++stats_.dependency_checks;
  const GridMap& m = *problem_.map;
  const int cells = m.cells();
  const ConstraintSet sa(ca, cells, m.width, problem_.goals[a]);
  const ConstraintSet sb(cb, cells, m.width, problem_.goals[b]);
  const int ta = static_cast<int>(ma.layers.size()) - 1;
  const int tb = static_cast<int>(mb.layers.size()) - 1;
  const int horizon = std::max(ta, tb);
  auto layer = [](const Mdd& md, int t) -> const std::vector<int>& {
    return md.layers[static_cast<size_t>(std::min(t, static_cast<int>(md.layers.size()) - 1))];
  };
  auto adjacent = [&](int u, int v) {
    const int d = std::abs(u - v);
    return d == 0 || d == m.width || (d == 1 && u / m.width == v / m.width);
  };
  std::vector<std::pair<int, int>> frontier{{problem_.starts[a], problem_.starts[b]}};
  std::unordered_set<long> seen;
  long work = 0;
  bool result = false;
  for (int t = 0; t < horizon && !result; ++t) {
    std::vector<std::pair<int, int>> next;
    seen.clear();
    const auto& la = layer(ma, t + 1);
    const auto& lb = layer(mb, t + 1);
    for (const auto& [u, v] : frontier) {
      for (int u2 : la) {
        if (!adjacent(u, u2) || !sa.edge_ok(u, u2, t, cells, m.width)) continue;
        for (int v2 : lb) {
          if (++work > 400000) {
            dependent_[{&ma, &mb}] = false;  // unknown: claim nothing
            return false;
          }
          if (u2 == v2 || (u2 == v && v2 == u && u != u2)) continue;
          if (!adjacent(v, v2) || !sb.edge_ok(v, v2, t, cells, m.width)) continue;
          if (seen.insert(static_cast<long>(u2) * cells + v2).second) next.push_back({u2, v2});
        }
      }
    }
    frontier = std::move(next);
    if (frontier.empty()) result = true;
  }
  dependent_[{&ma, &mb}] = result;
  return result;
}

std::optional<GridConflict> GridMapfEnv::choose_conflict(
    const std::vector<Path>& paths, const std::vector<std::vector<Constraint>>& constraints,
    long* num_conflicts, long* heuristic) {
  if (!options_.prioritize) {
    *heuristic = 0;
    return first_conflict(paths, num_conflicts);
  }
  Timer timer(&stats_.conflicts_s);
  const std::vector<GridConflict> all = all_conflicts(paths);
  std::set<std::pair<size_t, size_t>> pairs;
  for (const GridConflict& c : all) pairs.insert({c.a, c.b});
  *num_conflicts = static_cast<long>(pairs.size());
  *heuristic = 0;
  if (all.empty()) return std::nullopt;
  std::optional<GridConflict> best;
  int best_class = -1;
  std::set<std::pair<size_t, size_t>> cardinal_pairs;
  for (const GridConflict& c : all) {
    // Conflicts come in step order: a pair already known to be cardinal, or a
    // semi-cardinal one when a cardinal is known, cannot improve anything.
    if (cardinal_pairs.count({c.a, c.b}) != 0) continue;
    if (!options_.heuristic && best_class == 2) break;
    const bool fa = forced(mdd(c.a, constraints[c.a], paths[c.a]).single, c.step, c.cell, c.to);
    const int to_b = c.to < 0 ? -1 : c.cell;
    const int cell_b = c.to < 0 ? c.cell : c.to;
    const bool fb = forced(mdd(c.b, constraints[c.b], paths[c.b]).single, c.step, cell_b, to_b);
    const int cls = (fa ? 1 : 0) + (fb ? 1 : 0);
    if (cls == 2) cardinal_pairs.insert({c.a, c.b});
    if (cls > best_class) {
      best_class = cls;
      best = c;
    }
  }
  if (best_class == 2) {
    ++stats_.cardinal_splits;
  } else if (best_class == 1) {
    ++stats_.semi_cardinal_splits;
  } else {
    ++stats_.non_cardinal_splits;
  }
  std::set<std::pair<size_t, size_t>> edge_pairs = cardinal_pairs;
  if (options_.heuristic && options_.dependency) {
    for (const auto& [a, b] : pairs) {
      if (edge_pairs.count({a, b}) != 0) continue;
      const Mdd& ma = mdd(a, constraints[a], paths[a]);
      const Mdd& mb = mdd(b, constraints[b], paths[b]);
      if (dependent(a, ma, constraints[a], b, mb, constraints[b])) edge_pairs.insert({a, b});
    }
  }
  if (options_.heuristic && !edge_pairs.empty()) {
    std::vector<std::pair<int, int>> edges;
    for (const auto& [a, b] : edge_pairs)
      edges.push_back({static_cast<int>(a), static_cast<int>(b)});
    *heuristic = min_vertex_cover(edges);
  }
  return best;
}

std::vector<CbsChild<GridConstraint>> GridMapfEnv::constraints_from_conflict(
    const Conflict& c) const {
  std::vector<CbsChild<GridConstraint>> out(2);
  if (c.to < 0) {
    out[0].constraints.push_back({c.a, {c.step, c.cell, -1}});
    out[1].constraints.push_back({c.b, {c.step, c.cell, -1}});
  } else {
    out[0].constraints.push_back({c.a, {c.step, c.cell, c.to}});
    out[1].constraints.push_back({c.b, {c.step, c.to, c.cell}});
  }
  return out;
}

MapfResult solve_grid_mapf(const MapfProblem& problem, const GridMapfOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(options.time_limit_s));
  GridMapfEnv env(problem, options, deadline);
  Cbs<GridMapfEnv> cbs(env, CbsCost::kSumOfCosts, options.node_limit);
  CbsResult<GridPath> r = cbs.search();
  MapfResult out;
  out.outcome = r.outcome;
  out.paths = std::move(r.paths);
  out.sum_of_costs = r.cost;
  out.lower_bound = r.lower_bound;
  out.expanded = r.expanded;
  out.generated = r.generated;
  out.stats = env.stats();
  out.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace mrmp
