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
    : problem_(problem),
      options_(options),
      deadline_(deadline),
      distances_(std::make_shared<std::unordered_map<int, std::vector<int>>>()),
      scratch_(std::make_shared<Scratch>()) {}

GridMapfEnv::GridMapfEnv(const MapfProblem& problem, const GridMapfOptions& options,
                         std::chrono::steady_clock::time_point deadline, const GridMapfEnv& parent,
                         std::vector<std::vector<Constraint>> base)
    : problem_(problem),
      options_(options),
      deadline_(deadline),
      distances_(parent.distances_),
      base_(std::move(base)),
      scratch_(parent.scratch_) {}

std::vector<GridConstraint> GridMapfEnv::with_base(size_t agent,
                                                   const std::vector<Constraint>& cs) const {
  if (base_.empty() || base_[agent].empty()) return cs;
  std::vector<Constraint> all = base_[agent];
  all.insert(all.end(), cs.begin(), cs.end());
  return all;
}

bool GridMapfEnv::stop() const {
  if (stopped_) return true;
  if ((++stop_counter_ & 63) == 0 && std::chrono::steady_clock::now() >= deadline_) {
    stopped_ = true;
  }
  return stopped_;
}

const std::vector<int>& GridMapfEnv::distances_to(int goal) {
  auto it = distances_->find(goal);
  if (it != distances_->end()) return it->second;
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
  return distances_->emplace(goal, std::move(d)).first->second;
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
  std::unordered_set<long> vertex;            // step * cells + cell
  std::unordered_set<long> edge;              // (step * cells + cell) * 4 + direction
  std::unordered_map<int, int> blocked_from;  // cell -> first step of a range without end
  int last_step = -1;                         // latest step any constraint names
  int goal_free_from = 0;  // earliest arrival with no vertex constraint at the goal after
  int arrive_after = -1;   // the arrival must be later than this

  ConstraintSet(const std::vector<GridConstraint>& cs, int cells, int width, int goal) {
    for (const GridConstraint& c : cs) {
      last_step = std::max(last_step, c.step + (c.to >= 0 ? 1 : 0));
      if (c.to == GridConstraint::kArriveAfter) {
        arrive_after = std::max(arrive_after, c.step);
      } else if (c.to >= 0) {
        edge.insert(key(c.step, c.cell, c.to, cells, width));
      } else if (c.until == GridConstraint::kForever) {
        auto [it, fresh] = blocked_from.emplace(c.cell, c.step);
        if (!fresh) it->second = std::min(it->second, c.step);
        if (c.cell == goal) goal_free_from = GridConstraint::kForever;  // it can never rest there
      } else {
        const int last = std::max(c.step, c.until);
        last_step = std::max(last_step, last);
        for (int t = c.step; t <= last; ++t) vertex.insert(static_cast<long>(t) * cells + c.cell);
        if (c.cell == goal) goal_free_from = std::max(goal_free_from, last + 1);
      }
    }
  }
  static long key(int step, int from, int to, int cells, int width) {
    const int d = to == from + 1 ? 0 : to == from - 1 ? 1 : to == from + width ? 2 : 3;
    return (static_cast<long>(step) * cells + from) * 4 + d;
  }
  bool vertex_ok(int cell, int step, int cells) const {
    if (!blocked_from.empty()) {
      const auto it = blocked_from.find(cell);
      if (it != blocked_from.end() && step >= it->second) return false;
    }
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

// One space-time A* kept in one piece (about 110 lines): its scratch arrays,
// state encoding and goal test are shared by the loop and read best together.
bool GridMapfEnv::low_level(size_t agent, const std::vector<Constraint>& own,
                            const std::vector<Path>& paths, Path* path) {
  Timer timer(&stats_.low_level_s);
  const std::vector<Constraint> constraints = with_base(agent, own);
  ++stats_.low_level_calls;
  const GridMap& m = *problem_.map;
  const int cells = m.cells();
  const int start = problem_.starts[agent];
  const int goal = problem_.goals[agent];
  const std::vector<int>& dist = distances_to(goal);
  if (dist[static_cast<size_t>(start)] < 0) return false;
  const ConstraintSet cs(constraints, cells, m.width, goal);
  if (!cs.vertex_ok(start, 0, cells)) return false;
  if (cs.goal_free_from == GridConstraint::kForever) return false;
  const ConflictTable cat(paths, agent, cells);
  // After the last constraint the agent can walk straight to the goal, so an
  // earliest arrival is never later than this.
  int reachable = 0;
  for (int d : dist) reachable += d >= 0 ? 1 : 0;
  const int horizon = cs.last_step + 1 + reachable;

  // States are step * stride + cell; with an arrival constraint, cell index
  // `waited` is the goal reached by waiting there, which is no arrival.
  const int stride = cells + 1;
  const int waited = cells;
  const bool mark_waits = cs.arrive_after >= 0;
  auto real = [&](int c) { return c == waited ? goal : c; };
  const size_t need = static_cast<size_t>(horizon + 1) * static_cast<size_t>(stride);
  Scratch& sc = *scratch_;
  if (sc.stamp.size() < need) {
    sc.stamp.assign(need, 0);
    sc.best_conflicts.assign(need, 0);
    sc.parent.assign(need, -1);
    sc.generation = 0;
  }
  if (++sc.generation == 0) {
    std::fill(sc.stamp.begin(), sc.stamp.end(), 0);
    sc.generation = 1;
  }
  std::vector<uint32_t>& stamp = sc.stamp;
  std::vector<int>& best_conflicts = sc.best_conflicts;
  std::vector<int>& parent = sc.parent;
  const uint32_t generation = sc.generation;
  // (f, conflicts, -step, state, terminal): lowest f, then fewest conflicts, then deepest.
  using Entry = std::tuple<int, int, int, long, bool>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  auto push = [&](int cell, int t, int conflicts, long from) {
    const long s = static_cast<long>(t) * stride + cell;
    const size_t si = static_cast<size_t>(s);
    if (stamp[si] == generation && best_conflicts[si] <= conflicts) return;
    stamp[si] = generation;
    best_conflicts[si] = conflicts;
    parent[si] = static_cast<int>(from);
    open.emplace(t + dist[static_cast<size_t>(real(cell))], conflicts, -t, s, false);
    if (cell == goal && t >= cs.goal_free_from && t > cs.arrive_after) {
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
    const int cell = real(static_cast<int>(s % stride));
    if (terminal) {
      found = true;
      found_state = s;
      break;
    }
    if (best_conflicts[static_cast<size_t>(s)] != conflicts) continue;  // stale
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
      const int state = mark_waits && to == goal && cell == goal ? waited : to;
      push(state, t + 1, conflicts + cat.move(cell, to, t), s);
    }
  }
  stats_.low_level_expansions += expansions;
  if (!found) return false;
  path->clear();
  for (long s = found_state; s >= 0; s = parent[static_cast<size_t>(s)]) {
    path->push_back(real(static_cast<int>(s % stride)));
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
        GridConflict x;
        x.a = static_cast<size_t>(o);
        x.b = a;
        x.step = static_cast<int>(t);
        x.cell = c;
        out.push_back(std::move(x));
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
        GridConflict x;
        x.a = a;
        x.b = static_cast<size_t>(b);
        x.step = static_cast<int>(t);
        x.cell = from;
        x.to = to;
        out.push_back(std::move(x));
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
                     (static_cast<size_t>(c.cell) * 7919u) ^ static_cast<size_t>(c.to + 2) ^
                     (static_cast<size_t>(c.until + 1) * 131u);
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

namespace {

// Whether some path of the MDD (its cells per step, moves between adjacent
// cells of consecutive steps; then resting at its goal) obeys `extra` too.
// It may accept a path the agent's own edge constraints rule out, so
// "false" is certain: every path of the agent's cost breaks `extra`.
bool mdd_can_avoid(const GridMap& m, const std::vector<std::vector<int>>& layers,
                   const std::vector<GridConstraint>& extra) {
  const int cells = m.cells();
  const int arrival = static_cast<int>(layers.size()) - 1;
  const int goal = layers.back().front();
  const ConstraintSet cs(extra, cells, m.width, goal);
  // The MDD's paths rest at the goal from `arrival` at the latest.
  if (arrival < cs.goal_free_from || arrival <= cs.arrive_after) return false;
  std::vector<int> now;
  for (int c : layers[0]) {
    if (cs.vertex_ok(c, 0, cells)) now.push_back(c);
  }
  std::vector<uint8_t> on(static_cast<size_t>(cells), 0);
  for (int t = 0; t < arrival && !now.empty(); ++t) {
    for (int c : now) on[static_cast<size_t>(c)] = 1;
    std::vector<int> next;
    for (int c : layers[static_cast<size_t>(t) + 1]) {
      if (!cs.vertex_ok(c, t + 1, cells)) continue;
      int nb[5];
      int k = m.neighbours(c, nb);
      nb[k++] = c;
      for (int i = 0; i < k; ++i) {
        if (on[static_cast<size_t>(nb[i])] != 0 && cs.edge_ok(nb[i], c, t, cells, m.width)) {
          next.push_back(c);
          break;
        }
      }
    }
    for (int c : now) on[static_cast<size_t>(c)] = 0;
    now = std::move(next);
  }
  return !now.empty();
}

// The last step up to which the path moves, from step 0 on, only by +x or +y
// in the frame that scales x by fx and y by fy (each +1 or -1).
int monotone_run(const GridMap& m, const GridPath& p, int fx, int fy) {
  int t = 0;
  while (static_cast<size_t>(t) + 1 < p.size()) {
    const int dx = (p[static_cast<size_t>(t) + 1] % m.width - p[static_cast<size_t>(t)] % m.width);
    const int dy = (p[static_cast<size_t>(t) + 1] / m.width - p[static_cast<size_t>(t)] / m.width);
    if (!((dx * fx == 1 && dy == 0) || (dx == 0 && dy * fy == 1))) break;
    ++t;
  }
  return t;
}

}  // namespace

bool GridMapfEnv::make_target(Conflict* c, const std::vector<Path>& paths) {
  if (!options_.target || c->to >= 0) return false;
  for (int side = 0; side < 2; ++side) {
    const size_t x = side == 0 ? c->a : c->b;  // at its goal
    const size_t y = side == 0 ? c->b : c->a;
    if (c->cell != problem_.goals[x] || c->step < grid_arrival(paths[x])) continue;
    c->a = x;
    c->b = y;
    c->kind = GridConflictKind::kTarget;
    c->first = {{c->step, c->cell, GridConstraint::kArriveAfter, -1}};
    c->second = {{c->step, c->cell, -1, GridConstraint::kForever}};
    return true;
  }
  return false;
}

// A rectangle conflict (as in CBSH-R, from the agents' starts): both agents
// move, from step 0 to the conflict, only in one x and one y direction; in
// that frame (x' = fx x, y' = fy y) an agent at (x', y') is there at step
// tau + x' + y', the same tau for both. Let V be the agent that starts at
// the larger x', H the other (it starts at the larger y'), and (X, Y) a
// corner at least (V's x', H's y'). Any path that is at a cell of V's
// barrier {(x', Y): x' from V's start to X} at step tau + x' + Y has moved
// by +x'/+y' only since step 0 (t - x' - y' never decreases along a path),
// and likewise for H's barrier {(X, y'): y' from H's start to Y}: two such
// staircases, one from above entering every column the other spans, must
// share a cell, at the same step. So each conflict-free pair of paths
// avoids one barrier: the children bar V from its barrier, H from its.
// (X, Y) is where the two runs end (the far corner of the rectangle), or
// the conflict's cell when the agents' paths do not both reach their
// barriers at that corner.
bool GridMapfEnv::make_rectangle(Conflict* c, const std::vector<Path>& paths) {
  if (!options_.rectangle || c->to >= 0) return false;
  const GridMap& m = *problem_.map;
  const int w = m.width;
  for (int f = 0; f < 4; ++f) {
    const int fx = f % 2 == 0 ? 1 : -1;
    const int fy = f < 2 ? 1 : -1;
    const Path& pa = paths[c->a];
    const Path& pb = paths[c->b];
    const int ra = monotone_run(m, pa, fx, fy);
    const int rb = monotone_run(m, pb, fx, fy);
    if (ra < c->step || rb < c->step) continue;
    auto fxy = [&](int cell) { return std::pair<int, int>{fx * (cell % w), fy * (cell / w)}; };
    const bool a_vertical = fxy(pa[0]).first > fxy(pb[0]).first;
    const Path& pv = a_vertical ? pa : pb;
    const Path& ph = a_vertical ? pb : pa;
    const int rv = a_vertical ? ra : rb;
    const int rh = a_vertical ? rb : ra;
    const auto [sx, unused_v] = fxy(pv[0]);
    const auto [unused_h, sy] = fxy(ph[0]);
    (void)unused_v;
    (void)unused_h;
    const auto [vx, vy] = fxy(c->cell);
    const int tau = c->step - vx - vy;
    const auto [gvx, gvy] = fxy(pv[static_cast<size_t>(rv)]);
    const auto [ghx, ghy] = fxy(ph[static_cast<size_t>(rh)]);
    auto barriers = [&](int X, int Y, std::vector<GridConstraint>* bv,
                        std::vector<GridConstraint>* bh) {
      bool hit_v = false, hit_h = false;
      bv->clear();
      bh->clear();
      for (int x = sx; x <= X; ++x) {
        const int cell = (fy * Y) * w + fx * x;
        const int t = tau + x + Y;
        if (m.free(cell)) bv->push_back({t, cell, -1, -1});
        hit_v = hit_v || cell_at(pv, t) == cell;
      }
      for (int y = sy; y <= Y; ++y) {
        const int cell = (fy * y) * w + fx * X;
        const int t = tau + X + y;
        if (m.free(cell)) bh->push_back({t, cell, -1, -1});
        hit_h = hit_h || cell_at(ph, t) == cell;
      }
      return hit_v && hit_h;
    };
    std::vector<GridConstraint> bv, bh;
    if (!barriers(std::min(gvx, ghx), std::min(gvy, ghy), &bv, &bh)) barriers(vx, vy, &bv, &bh);
    if (bv.size() <= 1 && bh.size() <= 1) return false;  // a single cell: the standard split
    c->kind = GridConflictKind::kRectangle;
    c->first = a_vertical ? bv : bh;
    c->second = a_vertical ? bh : bv;
    return true;
  }
  return false;
}

int GridMapfEnv::classify(Conflict* c, const std::vector<Path>& paths,
                          const std::vector<std::vector<Constraint>>& constraints) {
  const Mdd& ma = mdd(c->a, constraints[c->a], paths[c->a]);
  const Mdd& mb = mdd(c->b, constraints[c->b], paths[c->b]);
  const bool fa = forced(ma.single, c->step, c->cell, c->to);
  const int to_b = c->to < 0 ? -1 : c->cell;
  const int cell_b = c->to < 0 ? c->cell : c->to;
  const bool fb = forced(mb.single, c->step, cell_b, to_b);
  const int standard = (fa ? 1 : 0) + (fb ? 1 : 0);
  Conflict r = *c;
  if (make_target(&r, paths) || make_rectangle(&r, paths)) {
    // make_target may swap the agents.
    const Mdd& ra = r.a == c->a ? ma : mb;
    const Mdd& rb = r.a == c->a ? mb : ma;
    const GridMap& m = *problem_.map;
    const int cls = (mdd_can_avoid(m, ra.layers, r.first) ? 0 : 1) +
                    (mdd_can_avoid(m, rb.layers, r.second) ? 0 : 1);
    if (cls >= standard) {
      *c = std::move(r);
      return cls;
    }
  }
  return standard;
}

namespace {

// The minimum of sum x_v over integers x_v >= 0 with x_u + x_v >= w for each
// edge (u, v, w) of one connected component, by depth-first search over the
// vertices' values; a lower bound (a matching's weight) when `budget` runs out.
long component_cover(const std::vector<int>& verts,
                     const std::vector<std::tuple<int, int, long>>& edges, long* budget) {
  const size_t n = verts.size();
  std::vector<std::vector<long>> w(n, std::vector<long>(n, 0));
  std::vector<long> most(n, 0);
  auto index = [&](int v) {
    return static_cast<size_t>(std::lower_bound(verts.begin(), verts.end(), v) - verts.begin());
  };
  for (const auto& [u, v, x] : edges) {
    const size_t i = index(u), j = index(v);
    w[i][j] = w[j][i] = std::max(w[i][j], x);
    most[i] = std::max(most[i], x);
    most[j] = std::max(most[j], x);
  }
  long best = 0;
  for (long x : most) best += x;  // every vertex at its heaviest edge: a cover
  std::vector<long> value(n, 0);
  std::function<void(size_t, long)> dfs = [&](size_t i, long sum) {
    if (sum >= best || --*budget < 0) return;
    if (i == n) {
      best = sum;
      return;
    }
    long lo = 0;
    for (size_t j = 0; j < i; ++j) lo = std::max(lo, w[i][j] - value[j]);
    for (long x = lo; x <= std::max(lo, most[i]); ++x) {
      value[i] = x;
      dfs(i + 1, sum + x);
    }
  };
  dfs(0, 0);
  if (*budget >= 0) return best;
  // Out of budget: disjoint edges each need their weight.
  std::vector<std::tuple<long, int, int>> by_weight;
  for (const auto& [u, v, x] : edges) by_weight.push_back({-x, u, v});
  std::sort(by_weight.begin(), by_weight.end());
  std::set<int> used;
  long bound = 0;
  for (const auto& [x, u, v] : by_weight) {
    if (used.count(u) != 0 || used.count(v) != 0) continue;
    used.insert(u);
    used.insert(v);
    bound -= x;
  }
  return bound;
}

// The minimum weighted vertex cover (see component_cover), per component.
long min_weighted_cover(const std::vector<std::tuple<int, int, long>>& edges) {
  std::map<int, std::vector<int>> adjacent;
  for (const auto& [u, v, x] : edges) {
    adjacent[u].push_back(v);
    adjacent[v].push_back(u);
  }
  std::set<int> seen;
  long total = 0;
  for (const auto& [root, unused] : adjacent) {
    (void)unused;
    if (!seen.insert(root).second) continue;
    std::vector<int> verts{root};
    for (size_t head = 0; head < verts.size(); ++head) {
      for (int v : adjacent[verts[head]]) {
        if (seen.insert(v).second) verts.push_back(v);
      }
    }
    std::sort(verts.begin(), verts.end());
    std::vector<std::tuple<int, int, long>> mine;
    for (const auto& e : edges) {
      if (std::binary_search(verts.begin(), verts.end(), std::get<0>(e))) mine.push_back(e);
    }
    long budget = 20000;
    total += component_cover(verts, mine, &budget);
  }
  return total;
}

}  // namespace

long GridMapfEnv::pair_weight(size_t a, size_t b, bool cardinal, const std::vector<Path>& paths,
                              const std::vector<std::vector<Constraint>>& constraints) {
  MddKey key{a * num_agents() + b, constraints[a]};
  key.constraints.push_back({-1, -1, -1, -1});  // between the two agents' constraints
  key.constraints.insert(key.constraints.end(), constraints[b].begin(), constraints[b].end());
  const auto it = pair_weights_.find(key);
  if (it != pair_weights_.end()) return it->second;
  long weight = 0;
  if (cardinal || dependent(a, mdd(a, constraints[a], paths[a]), constraints[a], b,
                            mdd(b, constraints[b], paths[b]), constraints[b])) {
    ++stats_.pair_searches;
    MapfProblem pair{problem_.map,
                     {problem_.starts[a], problem_.starts[b]},
                     {problem_.goals[a], problem_.goals[b]}};
    GridMapfOptions o = options_;
    o.weighted = false;
    o.suboptimality = 1.0;
    GridMapfEnv env(pair, o, deadline_, *this,
                    {with_base(a, constraints[a]), with_base(b, constraints[b])});
    Cbs<GridMapfEnv> cbs(env, CbsCost::kSumOfCosts, options_.pair_node_limit);
    const CbsResult<GridPath> r = cbs.search();
    const long now = grid_arrival(paths[a]) + grid_arrival(paths[b]);
    if (r.outcome == CbsOutcome::kSolved) {
      weight = r.cost - now;
    } else if (r.outcome == CbsOutcome::kNoSolution) {
      weight = kNoPairSolution;  // the node has no solution at all
    } else {
      weight = std::max(1L, r.lower_bound - now);  // dependent: at least 1
    }
    if (r.outcome == CbsOutcome::kStopped) return weight;  // not for the memo: it may be cut short
  }
  pair_weights_.emplace(std::move(key), weight);
  return weight;
}

long GridMapfEnv::heuristic(const std::set<std::pair<size_t, size_t>>& pairs,
                            const std::set<std::pair<size_t, size_t>>& cardinal_pairs,
                            const std::vector<Path>& paths,
                            const std::vector<std::vector<Constraint>>& constraints) {
  if (!options_.heuristic) return 0;
  std::vector<std::tuple<int, int, long>> edges;
  bool unit = true;
  for (const auto& [a, b] : pairs) {
    const bool cardinal = cardinal_pairs.count({a, b}) != 0;
    long w = cardinal ? 1 : 0;
    if (options_.dependency && options_.weighted) {
      w = pair_weight(a, b, cardinal, paths, constraints);
    } else if (options_.dependency && !cardinal) {
      const Mdd& ma = mdd(a, constraints[a], paths[a]);
      const Mdd& mb = mdd(b, constraints[b], paths[b]);
      w = dependent(a, ma, constraints[a], b, mb, constraints[b]) ? 1 : 0;
    }
    if (w >= kNoPairSolution) return kNoPairSolution;
    if (w > 0) edges.push_back({static_cast<int>(a), static_cast<int>(b), w});
    unit = unit && w <= 1;
  }
  if (edges.empty()) return 0;
  if (!unit) return min_weighted_cover(edges);
  std::vector<std::pair<int, int>> plain;
  for (const auto& [a, b, w] : edges) plain.push_back({a, b});
  return min_vertex_cover(plain);
}

std::optional<GridConflict> GridMapfEnv::choose_conflict(
    const std::vector<Path>& paths, const std::vector<std::vector<Constraint>>& own,
    long* num_conflicts, long* heuristic_out) {
  if (!options_.prioritize) {
    *heuristic_out = 0;
    return first_conflict(paths, num_conflicts);
  }
  Timer timer(&stats_.conflicts_s);
  std::vector<std::vector<Constraint>> merged;
  if (!base_.empty()) {
    for (size_t a = 0; a < own.size(); ++a) merged.push_back(with_base(a, own[a]));
  }
  const std::vector<std::vector<Constraint>>& constraints = base_.empty() ? own : merged;
  std::vector<GridConflict> all = all_conflicts(paths);
  std::set<std::pair<size_t, size_t>> pairs;
  for (const GridConflict& c : all) pairs.insert({c.a, c.b});
  *num_conflicts = static_cast<long>(pairs.size());
  *heuristic_out = 0;
  if (all.empty()) return std::nullopt;
  std::optional<GridConflict> best;
  int best_rank = -1;
  std::set<std::pair<size_t, size_t>> cardinal_pairs;
  for (GridConflict& c : all) {
    // Conflicts come in step order: a pair already known to be cardinal, or a
    // semi-cardinal one when a cardinal is known, cannot improve anything.
    if (cardinal_pairs.count({c.a, c.b}) != 0) continue;
    if (!options_.heuristic && best_rank >= 4) break;
    const std::pair<size_t, size_t> pair{c.a, c.b};
    const int cls = classify(&c, paths, constraints);
    if (cls == 2) cardinal_pairs.insert(pair);
    // Among equal classes the reasoned split (target, rectangle) first.
    const int rank = 2 * cls + (c.kind == GridConflictKind::kStandard ? 0 : 1);
    if (rank > best_rank) {
      best_rank = rank;
      best = std::move(c);
    }
  }
  const int best_class = best_rank / 2;
  if (best_class == 2) {
    ++stats_.cardinal_splits;
  } else if (best_class == 1) {
    ++stats_.semi_cardinal_splits;
  } else {
    ++stats_.non_cardinal_splits;
  }
  if (best->kind == GridConflictKind::kTarget) ++stats_.target_splits;
  if (best->kind == GridConflictKind::kRectangle) ++stats_.rectangle_splits;
  *heuristic_out = heuristic(pairs, cardinal_pairs, paths, constraints);
  return best;
}

std::vector<CbsChild<GridConstraint>> GridMapfEnv::constraints_from_conflict(
    const Conflict& c) const {
  std::vector<CbsChild<GridConstraint>> out(2);
  if (c.kind != GridConflictKind::kStandard) {
    for (const GridConstraint& x : c.first) out[0].constraints.push_back({c.a, x});
    for (const GridConstraint& x : c.second) out[1].constraints.push_back({c.b, x});
  } else if (c.to < 0) {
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
  Cbs<GridMapfEnv> cbs(env, CbsCost::kSumOfCosts, options.node_limit,
                       std::numeric_limits<long>::max(), options.suboptimality);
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
