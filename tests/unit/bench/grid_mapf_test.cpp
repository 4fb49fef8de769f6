// MAPF on a 4-connected grid: the MovingAI importer, the independent
// solution check, and CBS (Cbs<GridMapfEnv>) against a second solver written
// apart from it, a joint-state A* over the product grid, on many small
// instances.
#include "mrmp/bench/grid_mapf.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iostream>
#include <iterator>
#include <queue>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "mrmp/bench/movingai.h"

namespace mrmp {
namespace {

GridMap grid_from(const std::vector<std::string>& rows) {
  GridMap m;
  m.height = static_cast<int>(rows.size());
  m.width = static_cast<int>(rows.front().size());
  for (const std::string& r : rows) {
    for (char c : r) m.blocked.push_back(c == '#' ? 1 : 0);
  }
  return m;
}

// ---------------------------------------------------------------------------
// The second solver: A* over joint states (every agent's cell and whether it
// has finished). Each step every unfinished agent moves to a 4-neighbour or
// waits and pays 1; after a step an unfinished agent at its goal may finish,
// and from then on it stays there. An agent at its goal at step 0 may finish
// at once. The cost is therefore the sum of the steps at which agents finish,
// i.e. the sum of arrivals. Returns -1 when no joint plan exists.
long joint_astar(const GridMap& m, const std::vector<int>& starts, const std::vector<int>& goals) {
  const size_t k = starts.size();
  const int cells = m.cells();
  // Steps to each goal, by its own BFS.
  std::vector<std::vector<int>> dist(k, std::vector<int>(static_cast<size_t>(cells), -1));
  for (size_t a = 0; a < k; ++a) {
    std::queue<int> q;
    q.push(goals[a]);
    dist[a][static_cast<size_t>(goals[a])] = 0;
    while (!q.empty()) {
      const int c = q.front();
      q.pop();
      const int x = c % m.width, y = c / m.width;
      const int dx[] = {1, -1, 0, 0}, dy[] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        const int nx = x + dx[d], ny = y + dy[d];
        if (nx < 0 || ny < 0 || nx >= m.width || ny >= m.height) continue;
        const int n = ny * m.width + nx;
        if (m.blocked[static_cast<size_t>(n)] != 0 || dist[a][static_cast<size_t>(n)] >= 0) {
          continue;
        }
        dist[a][static_cast<size_t>(n)] = dist[a][static_cast<size_t>(c)] + 1;
        q.push(n);
      }
    }
    if (dist[a][static_cast<size_t>(starts[a])] < 0) return -1;
  }
  struct State {
    std::vector<int> at;
    unsigned done = 0;
  };
  auto encode = [&](const State& s) {
    uint64_t code = s.done;
    for (int c : s.at) code = code * static_cast<uint64_t>(cells) + static_cast<uint64_t>(c);
    return code;
  };
  auto h = [&](const State& s) {
    long sum = 0;
    for (size_t a = 0; a < k; ++a) {
      if ((s.done >> a & 1u) == 0) sum += dist[a][static_cast<size_t>(s.at[a])];
    }
    return sum;
  };
  const unsigned all = (1u << k) - 1;
  std::unordered_map<uint64_t, long> best;
  std::unordered_map<uint64_t, State> states;
  using Item = std::pair<long, uint64_t>;  // f, code
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  std::unordered_map<uint64_t, long> g_of;
  // Every way of finishing agents that stand at their goals.
  auto add_with_finishes = [&](State s, long g) {
    std::vector<size_t> can;
    for (size_t a = 0; a < k; ++a) {
      if ((s.done >> a & 1u) == 0 && s.at[a] == goals[a]) can.push_back(a);
    }
    for (unsigned sub = 0; sub < (1u << can.size()); ++sub) {
      State t = s;
      for (size_t i = 0; i < can.size(); ++i) {
        if (sub >> i & 1u) t.done |= 1u << can[i];
      }
      const uint64_t code = encode(t);
      auto it = g_of.find(code);
      if (it != g_of.end() && it->second <= g) continue;
      g_of[code] = g;
      states[code] = t;
      open.push({g + h(t), code});
    }
  };
  add_with_finishes(State{starts, 0}, 0);
  const int dx[] = {0, 1, -1, 0, 0}, dy[] = {0, 0, 0, 1, -1};
  while (!open.empty()) {
    const auto [f, code] = open.top();
    open.pop();
    const State s = states[code];
    const long g = g_of[code];
    if (f != g + h(s)) continue;  // stale
    if (s.done == all) return g;
    // Enumerate each unfinished agent's 5 moves.
    std::vector<size_t> movers;
    for (size_t a = 0; a < k; ++a) {
      if ((s.done >> a & 1u) == 0) movers.push_back(a);
    }
    std::vector<int> choice(movers.size(), 0);
    while (true) {
      State t = s;
      bool ok = true;
      for (size_t i = 0; i < movers.size() && ok; ++i) {
        const size_t a = movers[i];
        const int x = s.at[a] % m.width + dx[choice[i]];
        const int y = s.at[a] / m.width + dy[choice[i]];
        if (x < 0 || y < 0 || x >= m.width || y >= m.height) ok = false;
        if (ok && m.blocked[static_cast<size_t>(y * m.width + x)] != 0) ok = false;
        if (ok) t.at[a] = y * m.width + x;
      }
      for (size_t a = 0; a < k && ok; ++a) {
        for (size_t b = a + 1; b < k && ok; ++b) {
          if (t.at[a] == t.at[b]) ok = false;                                    // same cell
          if (t.at[a] == s.at[b] && t.at[b] == s.at[a] && t.at[a] != s.at[a]) {  // swap
            ok = false;
          }
        }
      }
      if (ok) add_with_finishes(t, g + static_cast<long>(movers.size()));
      size_t i = 0;
      while (i < choice.size() && ++choice[i] == 5) choice[i++] = 0;
      if (i == choice.size()) break;
    }
  }
  return -1;
}

// How CBS splits: plain (earliest conflict), cardinal first with the CG
// heuristic, and that plus the DG heuristic (these three without the
// symmetry reasoning and WDG); kAll: everything (the defaults).
enum class Mode { kPlain, kCardinal, kDependency, kAll };

GridMapfOptions options_of(Mode mode) {
  GridMapfOptions o;
  if (mode == Mode::kAll) return o;
  o.prioritize = mode != Mode::kPlain;
  o.heuristic = mode != Mode::kPlain;
  o.dependency = mode == Mode::kDependency;
  o.weighted = false;
  o.target = false;
  o.rectangle = false;
  return o;
}

MapfResult solve(const MapfProblem& p, GridMapfOptions o, long node_limit = 200000) {
  o.time_limit_s = 20;
  o.node_limit = node_limit;
  return solve_grid_mapf(p, o);
}

MapfResult cbs(const MapfProblem& p, Mode mode = Mode::kCardinal, long node_limit = 200000) {
  return solve(p, options_of(mode), node_limit);
}

// CBS's answer with options `o`: optimal (equal to `joint`, the joint A*'s
// optimum, -1: none), and accepted by the check.
// With `may_give_up`, running out of nodes is allowed (and no solution is
// claimed then); a solved answer must still be the optimum.
MapfResult expect_optimal_with(const MapfProblem& p, long joint, const GridMapfOptions& o,
                               const std::string& what, bool may_give_up = false) {
  const MapfResult r = solve(p, o, joint < 0 ? 300 : may_give_up ? 2000 : 200000);
  if (joint < 0) {
    EXPECT_NE(r.outcome, CbsOutcome::kSolved) << what;
    return r;
  }
  if (may_give_up && r.outcome == CbsOutcome::kNodeLimit) return r;
  EXPECT_EQ(r.outcome, CbsOutcome::kSolved) << what;
  if (r.outcome != CbsOutcome::kSolved) return r;
  EXPECT_EQ(r.sum_of_costs, joint) << what;
  EXPECT_EQ(mapf_sum_of_costs(r.paths), joint) << what;
  const auto violation = check_mapf_solution(p, r.paths);
  EXPECT_FALSE(violation.has_value()) << what << ": " << violation.value_or("");
  return r;
}

// CBS's answer: optimal (equal to the joint A*), and accepted by the check.
void expect_optimal(const MapfProblem& p, const std::string& what, Mode mode = Mode::kCardinal) {
  const long joint = joint_astar(*p.map, p.starts, p.goals);
  const MapfResult r = cbs(p, mode, joint < 0 ? 2000 : 200000);
  if (joint < 0) {
    EXPECT_NE(r.outcome, CbsOutcome::kSolved) << what;
    return;
  }
  ASSERT_EQ(r.outcome, CbsOutcome::kSolved) << what;
  EXPECT_EQ(r.sum_of_costs, joint) << what;
  EXPECT_EQ(mapf_sum_of_costs(r.paths), joint) << what;
  const auto violation = check_mapf_solution(p, r.paths);
  EXPECT_FALSE(violation.has_value()) << what << ": " << violation.value_or("");
}

TEST(GridMapf, CorridorWithPocketNeedsASidestep) {
  // Two agents swap ends of a corridor; only the pocket lets them pass. One
  // steps in and out (two extra steps): 3 + 3 + 2.
  const GridMap m = grid_from({"....", "#.##"});
  MapfProblem p{&m, {m.cell(0, 0), m.cell(3, 0)}, {m.cell(3, 0), m.cell(0, 0)}};
  EXPECT_EQ(joint_astar(m, p.starts, p.goals), 8);
  expect_optimal(p, "pocket");
  expect_optimal(p, "pocket plain", Mode::kPlain);
  expect_optimal(p, "pocket dg", Mode::kDependency);
  expect_optimal(p, "pocket all", Mode::kAll);
}

TEST(GridMapf, CrossingNeedsAWait) {
  const GridMap m = grid_from({"#.#", "...", "#.#"});
  MapfProblem p{&m, {m.cell(0, 1), m.cell(1, 0)}, {m.cell(2, 1), m.cell(1, 2)}};
  EXPECT_EQ(joint_astar(m, p.starts, p.goals), 5);  // 2 + 2 + one wait
  expect_optimal(p, "cross");
  expect_optimal(p, "cross dg", Mode::kDependency);
}

TEST(GridMapf, AgentAtItsGoalStepsAsideAndBack) {
  // Agent 0 starts on its goal in the corridor; agent 1 passes through, so 0
  // ducks into the pocket and returns: its arrival counts the detour.
  const GridMap m = grid_from({".....", "##.##"});
  MapfProblem p{&m, {m.cell(2, 0), m.cell(0, 0)}, {m.cell(2, 0), m.cell(4, 0)}};
  const long joint = joint_astar(m, p.starts, p.goals);
  EXPECT_EQ(joint, 7);  // agent 1: 4; agent 0: out at 2, back at 3
  expect_optimal(p, "goal holding");
  expect_optimal(p, "goal holding dg", Mode::kDependency);
  expect_optimal(p, "goal holding all", Mode::kAll);
  const MapfResult r = cbs(p);
  ASSERT_EQ(r.outcome, CbsOutcome::kSolved);
  EXPECT_EQ(grid_arrival(r.paths[0]), 3);
}

TEST(GridMapf, HeadOnInACorridorHasNoSolution) {
  const GridMap m = grid_from({"..."});
  MapfProblem p{&m, {m.cell(0, 0), m.cell(2, 0)}, {m.cell(2, 0), m.cell(0, 0)}};
  EXPECT_EQ(joint_astar(m, p.starts, p.goals), -1);
  const MapfResult r = cbs(p, Mode::kCardinal, 500);
  EXPECT_NE(r.outcome, CbsOutcome::kSolved);
}

TEST(GridMapf, GoalInAnotherComponentIsNoSolutionAtOnce) {
  const GridMap m = grid_from({"..#.."});
  MapfProblem p{&m, {m.cell(0, 0)}, {m.cell(4, 0)}};
  const MapfResult r = cbs(p);
  EXPECT_EQ(r.outcome, CbsOutcome::kNoSolution);
  EXPECT_EQ(r.expanded, 0);
}

// Random free cells, distinct, for starts and goals.
bool pick_cells(const GridMap& m, size_t k, std::mt19937& rng, std::vector<int>* starts,
                std::vector<int>* goals) {
  std::vector<int> free_cells;
  for (int c = 0; c < m.cells(); ++c) {
    if (m.free(c)) free_cells.push_back(c);
  }
  if (free_cells.size() < k + 1) return false;
  std::shuffle(free_cells.begin(), free_cells.end(), rng);
  starts->assign(free_cells.begin(), free_cells.begin() + static_cast<long>(k));
  std::shuffle(free_cells.begin(), free_cells.end(), rng);
  goals->assign(free_cells.begin(), free_cells.begin() + static_cast<long>(k));
  return true;
}

TEST(GridMapf, MatchesJointAStarOnRandomSmallGrids) {
  std::mt19937 rng(12345);
  int solved = 0, compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    GridMap m;
    m.width = 3 + static_cast<int>(rng() % 3);
    m.height = 3 + static_cast<int>(rng() % 3);
    const double density = 0.1 * static_cast<double>(rng() % 4);
    std::uniform_real_distribution<double> u(0, 1);
    for (int c = 0; c < m.cells(); ++c) m.blocked.push_back(u(rng) < density ? 1 : 0);
    const size_t k = 2 + rng() % 2;
    MapfProblem p;
    p.map = &m;
    if (!pick_cells(m, k, rng, &p.starts, &p.goals)) continue;
    ++compared;
    solved += joint_astar(m, p.starts, p.goals) >= 0 ? 1 : 0;
    expect_optimal(p, "random grid " + std::to_string(trial), static_cast<Mode>(trial % 4));
  }
  EXPECT_GT(compared, 250);
  EXPECT_GT(solved, 150);  // most are solvable, so the comparison is about costs
}

// The shared MovingAI folder beside the checkout, else the copy of a few of
// its files in tests/data/mapf.
std::filesystem::path mapf_data() {
  const auto shared = std::filesystem::path(MRMP_SOURCE_DIR) / ".." / "shared" / "data" / "mapf";
  if (std::filesystem::exists(shared / "random-32-32-10.map")) return shared;
  return std::filesystem::path(MRMP_SOURCE_DIR) / "tests" / "data" / "mapf";
}

TEST(GridMapf, MatchesJointAStarOnCutsOfTheBundledMaps) {
  const auto dir = mapf_data();
  if (!std::filesystem::exists(dir / "random-32-32-10.map")) GTEST_SKIP() << "no " << dir;
  std::mt19937 rng(777);
  int compared = 0;
  for (const char* name : {"random-32-32-10", "room-32-32-4", "maze-32-32-2", "empty-32-32"}) {
    const GridMap full = io::load_movingai_map((dir / (std::string(name) + ".map")).string());
    for (int trial = 0; trial < 30; ++trial) {
      // A w x h window of the map.
      GridMap m;
      m.width = 5 + static_cast<int>(rng() % 2);
      m.height = 5;
      const int x0 = static_cast<int>(rng() % static_cast<unsigned>(full.width - m.width));
      const int y0 = static_cast<int>(rng() % static_cast<unsigned>(full.height - m.height));
      for (int y = 0; y < m.height; ++y) {
        for (int x = 0; x < m.width; ++x) {
          m.blocked.push_back(full.blocked[static_cast<size_t>(full.cell(x0 + x, y0 + y))]);
        }
      }
      MapfProblem p;
      p.map = &m;
      const size_t k = trial % 3 == 0 ? 2 : 3;
      if (!pick_cells(m, k, rng, &p.starts, &p.goals)) continue;
      ++compared;
      expect_optimal(p, std::string(name) + " cut " + std::to_string(trial),
                     trial % 2 == 0 ? Mode::kCardinal : Mode::kDependency);
    }
  }
  EXPECT_GT(compared, 100);
}

// --- The CBSH2-RTC techniques, each against the joint A* -------------------

// The DG baseline, and each technique added to it alone, then all of them.
struct Technique {
  const char* name;
  bool weighted, target, rectangle;
};
const Technique kTechniques[] = {
    {"DG", false, false, false},       {"WDG", true, false, false}, {"target", false, true, false},
    {"rectangle", false, false, true}, {"all", true, true, true},
};

GridMapfOptions options_of(const Technique& t) {
  GridMapfOptions o = options_of(Mode::kDependency);
  o.weighted = t.weighted;
  o.target = t.target;
  o.rectangle = t.rectangle;
  return o;
}

// Small instances of three kinds: random grids with obstacles (2-3 agents),
// open grids (3-4 agents, where rectangles arise), and 6 x 5 windows of the
// bundled maps (3 agents).
std::vector<std::pair<GridMap, MapfProblem>> small_instances() {
  std::vector<std::pair<GridMap, MapfProblem>> out;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 240; ++trial) {
    GridMap m;
    const int kind = trial % 3;
    m.width = kind == 1 ? 4 + static_cast<int>(rng() % 2) : 4 + static_cast<int>(rng() % 3);
    m.height = kind == 1 ? 4 : 3 + static_cast<int>(rng() % 3);
    const double density = kind == 1 ? 0.0 : 0.1 * static_cast<double>(rng() % 4);
    for (int c = 0; c < m.cells(); ++c) m.blocked.push_back(u(rng) < density ? 1 : 0);
    const size_t k = kind == 1 ? 3 + rng() % 2 : 2 + rng() % 2;
    MapfProblem p;
    if (!pick_cells(m, k, rng, &p.starts, &p.goals)) continue;
    out.emplace_back(std::move(m), std::move(p));
  }
  const auto dir = mapf_data();
  for (const char* name : {"random-32-32-10", "room-32-32-4", "maze-32-32-2", "empty-32-32"}) {
    const auto file = dir / (std::string(name) + ".map");
    if (!std::filesystem::exists(file)) continue;
    const GridMap full = io::load_movingai_map(file.string());
    for (int trial = 0; trial < 15; ++trial) {
      GridMap m;
      m.width = 6;
      m.height = 5;
      const int x0 = static_cast<int>(rng() % static_cast<unsigned>(full.width - m.width));
      const int y0 = static_cast<int>(rng() % static_cast<unsigned>(full.height - m.height));
      for (int y = 0; y < m.height; ++y) {
        for (int x = 0; x < m.width; ++x) {
          m.blocked.push_back(full.blocked[static_cast<size_t>(full.cell(x0 + x, y0 + y))]);
        }
      }
      MapfProblem p;
      if (!pick_cells(m, 3, rng, &p.starts, &p.goals)) continue;
      out.emplace_back(std::move(m), std::move(p));
    }
  }
  return out;
}

// Every technique, alone and together, finds the joint A*'s optimum on every
// instance it solves within 2000 nodes (a few puzzles, agents shuffling
// round a narrow loop for dozens of steps, take CBS more), and each is
// exercised. The conflict-tree nodes expanded on the instances every
// variant solves are printed per technique (a record, not a target).
TEST(GridMapf, EachTechniqueMatchesJointAStar) {
  auto instances = small_instances();
  ASSERT_GT(instances.size(), 250u);
  constexpr size_t kN = std::size(kTechniques);
  long expanded[kN] = {};
  GridMapfStats used;
  int solvable = 0, counted = 0, unsolved = 0;
  for (size_t i = 0; i < instances.size(); ++i) {
    auto& [m, p] = instances[i];
    p.map = &m;
    const long joint = joint_astar(m, p.starts, p.goals);
    solvable += joint >= 0 ? 1 : 0;
    long nodes[kN] = {};
    bool all_solved = joint >= 0;
    for (size_t t = 0; t < kN; ++t) {
      const MapfResult r = expect_optimal_with(
          p, joint, options_of(kTechniques[t]),
          std::string(kTechniques[t].name) + " on instance " + std::to_string(i), true);
      if (joint < 0) continue;
      if (r.outcome != CbsOutcome::kSolved) {
        ++unsolved;
        all_solved = false;
      }
      nodes[t] = r.expanded;
      used.target_splits += r.stats.target_splits;
      used.rectangle_splits += r.stats.rectangle_splits;
      used.pair_searches += r.stats.pair_searches;
    }
    if (all_solved) {
      ++counted;
      for (size_t t = 0; t < kN; ++t) expanded[t] += nodes[t];
    }
  }
  EXPECT_GT(solvable, 150);
  EXPECT_LE(unsolved, 10);
  EXPECT_GT(used.target_splits, 0);
  EXPECT_GT(used.rectangle_splits, 0);
  EXPECT_GT(used.pair_searches, 0);
  for (size_t t = 0; t < kN; ++t) {
    std::cout << "[ nodes    ] " << kTechniques[t].name << ": " << expanded[t]
              << " conflict-tree nodes expanded on the " << counted
              << " instances every variant solved\n";
  }
}

TEST(GridMapf, RectangleResolvesACrossingInOneSplit) {
  // Two agents cross an open 8 x 8 grid, one mostly down, one mostly right,
  // both starting on the same anti-diagonal: every pair of their shortest
  // paths meets in the rectangle between them. Plain splitting on the cell
  // walks through the rectangle's symmetric pairs; the barrier split does not.
  const GridMap m = grid_from(std::vector<std::string>(8, "........"));
  MapfProblem p{&m, {m.cell(4, 0), m.cell(0, 4)}, {m.cell(5, 7), m.cell(7, 5)}};
  const long joint = joint_astar(m, p.starts, p.goals);
  EXPECT_EQ(joint, 8 + 8 + 1);
  const MapfResult with = expect_optimal_with(p, joint, options_of(kTechniques[3]), "rect");
  const MapfResult without = expect_optimal_with(p, joint, options_of(kTechniques[0]), "none");
  EXPECT_GT(with.stats.rectangle_splits, 0);
  EXPECT_LT(with.expanded, without.expanded);
}

TEST(GridMapf, TargetConflictOnAGoalInACorridor) {
  // Agent 0's goal is on agent 1's only way; agent 0 arrives first, so the
  // conflict comes after its arrival: a target conflict. Either agent 0
  // arrives after agent 1 has passed, or agent 1 never comes back.
  const GridMap m = grid_from({"......", "##.###"});
  MapfProblem p{&m, {m.cell(2, 1), m.cell(0, 0)}, {m.cell(3, 0), m.cell(5, 0)}};
  const long joint = joint_astar(m, p.starts, p.goals);
  ASSERT_GT(joint, 0);
  const MapfResult with = expect_optimal_with(p, joint, options_of(kTechniques[2]), "target");
  expect_optimal_with(p, joint, options_of(kTechniques[4]), "all");
  EXPECT_GT(with.stats.target_splits, 0);
}

TEST(GridMapf, SolvesABundledScenarioAndTheCheckAcceptsIt) {
  const auto dir = mapf_data();
  if (!std::filesystem::exists(dir / "empty-32-32.map")) GTEST_SKIP() << "no " << dir;
  const GridMap m = io::load_movingai_map((dir / "empty-32-32.map").string());
  const auto rows = io::load_movingai_scen((dir / "empty-32-32-random-1.scen").string());
  ASSERT_GE(rows.size(), 20u);
  const MapfProblem p = io::mapf_problem(m, rows, 20, "empty-32-32-random-1.scen");
  const MapfResult r = cbs(p);
  ASSERT_EQ(r.outcome, CbsOutcome::kSolved);
  EXPECT_FALSE(check_mapf_solution(p, r.paths).has_value());
  // No agent arrives before its distance; the total is at least their sum.
  GridMapfEnv env(p, GridMapfOptions{}, std::chrono::steady_clock::now());
  long alone = 0;
  for (size_t a = 0; a < p.starts.size(); ++a) {
    alone += env.distances_to(p.goals[a])[static_cast<size_t>(p.starts[a])];
  }
  EXPECT_GE(r.sum_of_costs, alone);
  EXPECT_EQ(r.lower_bound, r.sum_of_costs);
}

// --- The independent check --------------------------------------------------

TEST(GridMapfCheck, RejectsEachKindOfViolation) {
  const GridMap m = grid_from({"...", ".#.", "..."});
  MapfProblem p{&m, {m.cell(0, 0), m.cell(2, 0)}, {m.cell(2, 0), m.cell(0, 0)}};
  const int a = m.cell(0, 0), b = m.cell(1, 0), c = m.cell(2, 0);
  // Agent 0 along the top; agent 1 around the bottom.
  const GridPath bottom = {c, m.cell(2, 1), m.cell(2, 2), m.cell(1, 2), m.cell(0, 2), m.cell(0, 1),
                           a};
  EXPECT_FALSE(check_mapf_solution(p, {{a, b, c}, bottom}).has_value());
  EXPECT_EQ(mapf_sum_of_costs({{a, b, c}, bottom}), 2 + 6);
  // Swap: both along the top.
  auto swap = check_mapf_solution(p, {{a, b, b, c}, {c, c, b, a}});
  ASSERT_TRUE(swap.has_value());
  EXPECT_NE(swap->find("conflict"), std::string::npos);
  auto head_on = check_mapf_solution(p, {{a, b, c}, {c, b, a}});
  ASSERT_TRUE(head_on.has_value());
  EXPECT_NE(head_on->find("vertex"), std::string::npos);
  auto edge = check_mapf_solution(p, {{a, a, b, c}, {c, b, a, a}});
  EXPECT_TRUE(edge.has_value());  // exchanging a and b between steps 1 and 2
  EXPECT_NE(edge->find("swap"), std::string::npos);
  // Resting at the goal: agent 1 ends at a, agent 0 passes a later... here
  // agent 1 parks on agent 0's route.
  auto parked = check_mapf_solution(p, {{a, a, a, b, c}, {c, b, a}});
  EXPECT_TRUE(parked.has_value());
  EXPECT_TRUE(check_mapf_solution(p, {{a, c}, bottom}).has_value());                // jump
  EXPECT_TRUE(check_mapf_solution(p, {{a, m.cell(1, 1), c}, bottom}).has_value());  // obstacle
  EXPECT_TRUE(check_mapf_solution(p, {{b, c}, bottom}).has_value());                // start
  EXPECT_TRUE(check_mapf_solution(p, {{a, b}, bottom}).has_value());                // goal
  EXPECT_TRUE(check_mapf_solution(p, {{a, b, c}}).has_value());                     // missing path
}

// --- The importer -----------------------------------------------------------

template <class F>
io::MovingAiError error_of(F f) {
  try {
    f();
  } catch (const io::MovingAiError& e) {
    return e;
  }
  ADD_FAILURE() << "no MovingAiError";
  return io::MovingAiError("", 0, "");
}

const char* const kMap = "type octile\nheight 2\nwidth 3\nmap\n.@.\n..T\n";

TEST(MovingAi, ReadsAMap) {
  const GridMap m = io::parse_movingai_map(kMap, "m.map");
  EXPECT_EQ(m.width, 3);
  EXPECT_EQ(m.height, 2);
  EXPECT_FALSE(m.free(m.cell(1, 0)));
  EXPECT_FALSE(m.free(m.cell(2, 1)));
  EXPECT_TRUE(m.free(m.cell(0, 1)));
  // CRLF line endings too.
  const GridMap crlf = io::parse_movingai_map(
      "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@.\r\n..T\r\n", "c.map");
  EXPECT_EQ(crlf.blocked, m.blocked);
}

TEST(MovingAi, MapErrorsNameFileAndLine) {
  auto e = error_of([] { io::parse_movingai_map("type hex\nheight 2\nwidth 3\nmap\n", "a.map"); });
  EXPECT_EQ(e.file(), "a.map");
  EXPECT_EQ(e.line(), 1);
  e = error_of([] { io::parse_movingai_map("type octile\nheight x\nwidth 3\nmap\n", "a.map"); });
  EXPECT_EQ(e.line(), 2);
  e = error_of([] { io::parse_movingai_map("type octile\nheight 2\nwidth 0\nmap\n", "a.map"); });
  EXPECT_EQ(e.line(), 3);
  e = error_of([] { io::parse_movingai_map("type octile\nheight 2\nwidth 3\nmop\n", "a.map"); });
  EXPECT_EQ(e.line(), 4);
  e = error_of(
      [] { io::parse_movingai_map("type octile\nheight 2\nwidth 3\nmap\n...\n....\n", "a.map"); });
  EXPECT_EQ(e.line(), 6);
  EXPECT_NE(std::string(e.what()).find("a.map:6:"), std::string::npos) << e.what();
  e = error_of(
      [] { io::parse_movingai_map("type octile\nheight 2\nwidth 3\nmap\n.x.\n...\n", "a.map"); });
  EXPECT_EQ(e.line(), 5);
  EXPECT_NE(e.problem().find("'x'"), std::string::npos);
  e = error_of(
      [] { io::parse_movingai_map("type octile\nheight 3\nwidth 3\nmap\n...\n", "a.map"); });
  EXPECT_EQ(e.line(), 6);  // the missing row
  e = error_of(
      [] { io::parse_movingai_map("type octile\nheight 1\nwidth 3\nmap\n...\nextra\n", "a.map"); });
  EXPECT_EQ(e.line(), 6);
  e = error_of([] { io::load_movingai_map("/nonexistent/x.map"); });
  EXPECT_EQ(e.file(), "/nonexistent/x.map");
}

const char* const kScen =
    "version 1\n"
    "0\tm.map\t3\t2\t0\t0\t2\t0\t2.0\n"
    "0\tm.map\t3\t2\t0\t1\t1\t1\t1.0\n"
    "0\tm.map\t3\t2\t1\t1\t0\t0\t1.41\n";

TEST(MovingAi, ReadsAScenAndBuildsTheProblem) {
  const GridMap m = io::parse_movingai_map(kMap, "m.map");
  const auto rows = io::parse_movingai_scen(kScen, "m.scen");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].line, 3);
  EXPECT_EQ(rows[1].map, "m.map");
  const MapfProblem p = io::mapf_problem(m, rows, 2, "m.scen");
  EXPECT_EQ(p.starts, (std::vector<int>{m.cell(0, 0), m.cell(0, 1)}));
  EXPECT_EQ(p.goals, (std::vector<int>{m.cell(2, 0), m.cell(1, 1)}));
  // Rows 1 and 3: the third's goal (0,0) is the first's start, which is fine.
  EXPECT_EQ(io::mapf_problem(m, rows, 3, "m.scen").starts.size(), 3u);
}

TEST(MovingAi, ScenErrorsNameFileAndLine) {
  const GridMap m = io::parse_movingai_map(kMap, "m.map");
  auto e = error_of([] { io::parse_movingai_scen("version 2\n", "s.scen"); });
  EXPECT_EQ(e.line(), 1);
  e = error_of([] { io::parse_movingai_scen("0\tm.map\t3\t2\t0\t0\t2\t0\t2\n", "s.scen"); });
  EXPECT_EQ(e.line(), 1);
  e = error_of(
      [] { io::parse_movingai_scen("version 1\n\n0\tm.map\t3\t2\t0\t0\t2\t0\n", "s.scen"); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.problem().find("9 fields"), std::string::npos);
  e = error_of(
      [] { io::parse_movingai_scen("version 1\n0\tm.map\t3\t2\ta\t0\t2\t0\t2\n", "s.scen"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.problem().find("start_x"), std::string::npos);
  auto problem_error = [&](const std::string& row, size_t k = 1) {
    const auto rows = io::parse_movingai_scen("version 1\n" + row + "\n", "s.scen");
    return error_of([&] { io::mapf_problem(m, rows, k, "s.scen"); });
  };
  e = problem_error("0\tm.map\t3\t2\t1\t0\t2\t0\t1");  // start on '@'
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.problem().find("obstacle"), std::string::npos);
  e = problem_error("0\tm.map\t3\t2\t0\t0\t3\t0\t1");  // goal outside
  EXPECT_NE(e.problem().find("outside"), std::string::npos);
  e = problem_error("0\tm.map\t4\t2\t0\t0\t2\t0\t1");  // another map's size
  EXPECT_NE(e.problem().find("map"), std::string::npos);
  e = problem_error("0\tm.map\t3\t2\t0\t0\t2\t0\t1", 2);  // too many agents
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.file(), "s.scen");
  const auto dup = io::parse_movingai_scen(
      "version 1\n0\tm.map\t3\t2\t0\t0\t2\t0\t1\n0\tm.map\t3\t2\t0\t0\t0\t1\t1\n", "s.scen");
  e = error_of([&] { io::mapf_problem(m, dup, 2, "s.scen"); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.problem().find("start"), std::string::npos);
}

}  // namespace
}  // namespace mrmp
