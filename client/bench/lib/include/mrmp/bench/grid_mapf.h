// Classic MAPF on a 4-connected grid, solved by the same Cbs<Env> core as
// CBS-MP (cbs.h): the grid is one roadmap shared by every agent.
//
// The model (the MovingAI community's): one agent per cell, each step an agent
// moves to a 4-neighbour or waits; vertex conflicts (two agents in one cell at
// one step) and swap conflicts (two agents exchange cells in one step). An
// agent's arrival is the earliest step after which it never leaves its goal;
// it stays there forever after. The team cost is the sum of arrivals (waits
// after the final arrival are not counted).
//
// The low level is space-time A* with the exact distance to the goal (BFS from
// the goal on the grid, cached per goal) and goal holding; among equally short
// paths it prefers fewer conflicts with the other agents' current paths. The
// high level splits on cardinal conflicts first (from MDDs: every shortest
// path of the agent under its constraints passes there), then semi-cardinal,
// and orders nodes by cost + h with the CBSH heuristic h: a minimum vertex
// cover of the graph of agent pairs that cannot both keep their costs (a
// cardinal conflict, or, with `dependency`, MDDs that admit no conflict-free
// joint path: the DG heuristic). h is admissible, so the answer stays optimal.
// With `weighted` (WDG, as in CBSH2) each such pair weighs what its two-agent
// optimum costs above its current costs, and h is a minimum weighted vertex
// cover. The symmetry reasoning of CBSH2-RTC replaces a conflict's two
// children where it applies: target conflicts (an arrival constraint against
// a range constraint) and rectangle conflicts (two barriers); see
// GridConflict. (CBSH2-RTC's corridor reasoning is not implemented.)
// All of it goes through the hooks cbs.h already has (choose_conflict and
// constraints_from_conflict), so the roadmap environment is untouched.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mrmp/core/cbs.h"

namespace mrmp {

// A grid of cells, row-major: cell = y * width + x.
struct GridMap {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> blocked;  // 1 = obstacle, one entry per cell

  int cells() const { return width * height; }
  int cell(int x, int y) const { return y * width + x; }
  bool in_bounds(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  bool free(int c) const { return blocked[static_cast<size_t>(c)] == 0; }
  // Free 4-neighbours of c.
  int neighbours(int c, int out[4]) const;
};

struct MapfProblem {
  const GridMap* map = nullptr;
  std::vector<int> starts;  // cells, one per agent
  std::vector<int> goals;
};

// One agent's path: its cell at steps 0..arrival; it stays at the last cell after.
using GridPath = std::vector<int>;

// The agent's arrival: the earliest step after which it never leaves the
// path's last cell.
long grid_arrival(const GridPath& path);

// The independent solution check (written apart from the solver): every
// path starts at its start, ends at its goal, stays on free cells in bounds,
// moves to a 4-neighbour or waits each step, and no two agents share a cell
// or swap cells at any step (agents rest at their goals after their paths
// end). Returns the first violation, or nothing.
std::optional<std::string> check_mapf_solution(const MapfProblem& problem,
                                               const std::vector<GridPath>& paths);

// Sum of arrivals, as check_mapf_solution sees the paths.
long mapf_sum_of_costs(const std::vector<GridPath>& paths);

// A constraint on one agent: not at `cell` at `step` (vertex), or not moving
// cell -> to between `step` and step + 1 (edge, to >= 0); with `until` >
// step, not at `cell` at any step of [step, until] (a range; kForever: from
// `step` on); with to == kArriveAfter, an arrival later than `step` (the
// agent may not rest at its goal, `cell`, from `step` or earlier on).
struct GridConstraint {
  static constexpr int kForever = std::numeric_limits<int>::max();
  static constexpr int kArriveAfter = -2;
  int step = 0;
  int cell = -1;
  int to = -1;
  int until = -1;  // > step: a range of steps
  bool operator==(const GridConstraint& o) const {
    return step == o.step && cell == o.cell && to == o.to && until == o.until;
  }
};

// The kinds of split (see GridConflict).
enum class GridConflictKind : uint8_t { kStandard, kTarget, kRectangle };

// Agents a and b in one cell at `step` (to < 0), or a moving cell -> to while
// b moves to -> cell between `step` and step + 1. A standard conflict splits
// into "a not there" and "b not there"; the other kinds (the symmetry
// reasoning of CBSH2-RTC) carry their two children's constraints, on a in
// `first` and on b in `second`, each child excluding the conflict and
// together keeping every conflict-free pair of paths:
//   kTarget: b passes a's goal at `step`, after a's arrival. Either a arrives
//     later than `step`, or b is never at that cell from `step` on.
//   kRectangle: a and b, moving straight on from their starts, cross a
//     rectangle of cells; each child bars one agent from a side of it at the
//     steps it would be there (the proof is at make_rectangle).
struct GridConflict {
  size_t a = 0;
  size_t b = 0;
  int step = 0;
  int cell = -1;
  int to = -1;
  GridConflictKind kind = GridConflictKind::kStandard;
  std::vector<GridConstraint> first, second;
};

struct GridMapfStats {
  long low_level_calls = 0;
  long low_level_expansions = 0;
  long mdds_built = 0;
  long dependency_checks = 0;
  double low_level_s = 0;
  double conflicts_s = 0;  // finding, classifying conflicts and the heuristic (MDDs included)
  long cardinal_splits = 0;
  long semi_cardinal_splits = 0;
  long non_cardinal_splits = 0;
  long target_splits = 0;
  long rectangle_splits = 0;
  long pair_searches = 0;  // two-agent searches for the WDG weights
};

struct GridMapfOptions {
  double time_limit_s = 60;
  long node_limit = std::numeric_limits<long>::max();
  // Conflict prioritization (MDDs) and the CG heuristic; off = plain CBS
  // splitting on the earliest conflict.
  bool prioritize = true;
  bool heuristic = true;
  // Also count pairs whose MDDs admit no conflict-free joint path at their
  // current costs (the DG heuristic of CBSH), not only cardinal pairs.
  bool dependency = true;
  // The WDG heuristic (CBSH2): each dependent pair's edge weighs what the
  // pair's cheapest conflict-free paths under their constraints cost above
  // their current costs (a two-agent CBS), and h is a minimum weighted vertex
  // cover. Admissible like DG, and at least DG's h.
  bool weighted = true;
  // Symmetry reasoning (CBSH2-RTC): target conflicts, rectangles.
  bool target = true;
  bool rectangle = true;
  // The high level's focal bound w >= 1 (the low level stays optimal).
  double suboptimality = 1.0;
  // Conflict-tree expansions per WDG pair search; past it the pair's edge
  // weighs what the search proved (its lower bound).
  long pair_node_limit = 64;
};

// The environment for Cbs<GridMapfEnv> (see the contract at the top of cbs.h).
class GridMapfEnv {
 public:
  using Path = GridPath;
  using Conflict = GridConflict;
  using Constraint = GridConstraint;

  GridMapfEnv(const MapfProblem& problem, const GridMapfOptions& options,
              std::chrono::steady_clock::time_point deadline);
  // A sub-problem's environment (the WDG's pair searches): every agent also
  // obeys `base` (its constraints in the enclosing node), and the distance
  // tables are shared with `parent`.
  GridMapfEnv(const MapfProblem& problem, const GridMapfOptions& options,
              std::chrono::steady_clock::time_point deadline, const GridMapfEnv& parent,
              std::vector<std::vector<Constraint>> base);

  size_t num_agents() const { return problem_.starts.size(); }
  bool low_level(size_t agent, const std::vector<Constraint>& constraints,
                 const std::vector<Path>& paths, Path* path);
  long path_cost(const Path& path) const { return grid_arrival(path); }
  std::optional<Conflict> first_conflict(const std::vector<Path>& paths, long* num_conflicts);
  std::optional<Conflict> choose_conflict(const std::vector<Path>& paths,
                                          const std::vector<std::vector<Constraint>>& constraints,
                                          long* num_conflicts, long* heuristic);
  std::vector<CbsChild<Constraint>> constraints_from_conflict(const Conflict& conflict) const;
  std::pair<size_t, size_t> conflict_agents(const Conflict& c) const { return {c.a, c.b}; }
  bool stop() const;

  const GridMapfStats& stats() const { return stats_; }
  // Steps from every cell to `goal` (-1 where unreachable), cached.
  const std::vector<int>& distances_to(int goal);

 private:
  struct Mdd {
    std::vector<int> single;               // per step 0..arrival: the only cell, or -1
    std::vector<std::vector<int>> layers;  // per step 0..arrival: the cells
  };
  struct MddKey {
    size_t agent;
    std::vector<Constraint> constraints;
    bool operator==(const MddKey& o) const {
      return agent == o.agent && constraints == o.constraints;
    }
  };
  struct MddKeyHash {
    size_t operator()(const MddKey& k) const;
  };

  const Mdd& mdd(size_t agent, const std::vector<Constraint>& constraints, const Path& path);
  std::vector<Conflict> all_conflicts(const std::vector<Path>& paths) const;
  bool dependent(size_t a, const Mdd& ma, const std::vector<Constraint>& ca, size_t b,
                 const Mdd& mb, const std::vector<Constraint>& cb);
  // The conflict's class (0: non-cardinal, 1: semi, 2: cardinal), after
  // turning it into a target or rectangle conflict where one applies.
  int classify(Conflict* c, const std::vector<Path>& paths,
               const std::vector<std::vector<Constraint>>& constraints);
  bool make_target(Conflict* c, const std::vector<Path>& paths);
  bool make_rectangle(Conflict* c, const std::vector<Path>& paths);
  // The WDG edge weight of a conflicting pair: the pair's cheapest
  // conflict-free cost under its constraints (or a lower bound of it) above
  // `cost`, their current sum; 0 when independent.
  long pair_weight(size_t a, size_t b, bool cardinal, const std::vector<Path>& paths,
                   const std::vector<std::vector<Constraint>>& constraints);
  long heuristic(const std::set<std::pair<size_t, size_t>>& pairs,
                 const std::set<std::pair<size_t, size_t>>& cardinal_pairs,
                 const std::vector<Path>& paths,
                 const std::vector<std::vector<Constraint>>& constraints);
  std::vector<Constraint> with_base(size_t agent, const std::vector<Constraint>& cs) const;

  static constexpr long kNoPairSolution = 1L << 30;  // a pair weight: no paths at all
  const MapfProblem& problem_;
  GridMapfOptions options_;
  std::chrono::steady_clock::time_point deadline_;
  mutable long stop_counter_ = 0;
  mutable bool stopped_ = false;
  std::shared_ptr<std::unordered_map<int, std::vector<int>>> distances_;
  std::vector<std::vector<Constraint>> base_;                  // per agent; empty: none
  std::unordered_map<MddKey, long, MddKeyHash> pair_weights_;  // key: a, b and their constraints
  std::unordered_map<MddKey, Mdd, MddKeyHash> mdds_;           // node-based: references stay valid
  std::map<std::pair<const Mdd*, const Mdd*>, bool> dependent_;
  GridMapfStats stats_;
  // Low-level scratch, indexed by step * cells + cell, reused between calls
  // (and shared with the pair searches, which run between them).
  struct Scratch {
    std::vector<uint32_t> stamp;
    std::vector<int> best_conflicts;
    std::vector<int> parent;
    uint32_t generation = 0;
  };
  std::shared_ptr<Scratch> scratch_;
};

struct MapfResult {
  CbsOutcome outcome = CbsOutcome::kNoSolution;
  std::vector<GridPath> paths;
  long sum_of_costs = 0;
  long lower_bound = 0;
  long expanded = 0;   // conflict-tree nodes expanded
  long generated = 0;  // conflict-tree nodes generated
  double runtime_s = 0;
  GridMapfStats stats;
};

// CBS on the problem; starts and goals must be free, distinct cells.
MapfResult solve_grid_mapf(const MapfProblem& problem, const GridMapfOptions& options);

}  // namespace mrmp
