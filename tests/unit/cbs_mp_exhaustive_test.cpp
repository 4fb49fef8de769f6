// CBS-MP against an exhaustive search over the product of the same roadmaps.
//
// The exhaustive search, written here for the purpose and sharing nothing with
// the planner but the roadmaps and robots_collide, runs Dijkstra over joint
// states. At every whole step each agent is at a roadmap vertex, part way along
// an edge, or finished (resting at its goal for good). Agents at a vertex pick
// an edge, a one-step wait (when allowed) or, at their goal, finishing. A step
// is allowed when no two robots touch at any tenth of it. Paths are walks that
// may revisit vertices: the set CBS-MP's optimality is stated over.
#include <gtest/gtest.h>
#include <rapidcheck.h>

#include <map>
#include <queue>

#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp {
namespace {

struct AgentState {
  int from = -1;  // vertex we are at (to == -1) or left
  int to = -1;    // -1: at `from`
  int elapsed = 0;
  int steps = 0;
  bool finished = false;
  bool operator<(const AgentState& o) const {
    return std::tie(from, to, elapsed, steps, finished) <
           std::tie(o.from, o.to, o.elapsed, o.steps, o.finished);
  }
};
using JointState = std::vector<AgentState>;

Config config_of(const TeamAgent& a, const AgentState& s, double extra_fraction) {
  const Roadmap& rm = a.prm->roadmap();
  if (s.to < 0) return rm.vertex(s.from);
  const double f = (s.elapsed + extra_fraction) / s.steps;
  return a.robot->model().interpolate(rm.vertex(s.from), rm.vertex(s.to), f);
}

// Optimal team cost in steps, or -1 if none within `horizon` steps.
long exhaustive_optimum(const Team& team, Objective objective, bool allow_wait, int horizon) {
  const auto& agents = team.agents();
  const size_t n = agents.size();
  JointState start(n);
  for (size_t a = 0; a < n; ++a) start[a].from = agents[a].start;
  std::map<JointState, long> dist;
  std::map<JointState, int> depth;
  using Item = std::pair<long, JointState>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[start] = 0;
  depth[start] = 0;
  std::map<std::tuple<size_t, size_t, AgentState, AgentState, AgentState, AgentState>, bool>
      pair_ok;
  std::map<std::tuple<size_t, AgentState, AgentState>, std::vector<Config>> configs;
  // Agent a's configurations at the 11 tenths of a step from `cur` to `next`.
  auto step_configs = [&](size_t a, const AgentState& cur,
                          const AgentState& next) -> const std::vector<Config>& {
    auto [it, fresh] = configs.try_emplace(std::make_tuple(a, cur, next));
    if (fresh) {
      for (int k = 0; k <= 10; ++k) {
        if (cur.finished || (cur.to < 0 && next.to < 0 && next.from == cur.from)) {
          it->second.push_back(config_of(agents[a], cur, 0));
        } else if (cur.to >= 0) {
          it->second.push_back(config_of(agents[a], cur, k / 10.0));
        } else {
          const AgentState started{cur.from, next.to >= 0 ? next.to : next.from, 0,
                                   next.to >= 0 ? next.steps : 1, false};
          it->second.push_back(config_of(agents[a], started, k / 10.0));
        }
      }
    }
    return it->second;
  };
  open.push({0, start});
  while (!open.empty()) {
    auto [d, s] = open.top();
    open.pop();
    if (d != dist[s]) continue;
    bool done = true;
    for (const AgentState& a : s) done = done && a.finished;
    if (done) return d;
    auto relax = [&](const JointState& next, long nd, int next_depth) {
      auto it = dist.find(next);
      if (it == dist.end() || nd < it->second) {
        dist[next] = nd;
        depth[next] = next_depth;
        open.push({nd, next});
      }
    };
    // Finishing (resting at the goal for good) takes no time and costs nothing.
    for (size_t a = 0; a < n; ++a) {
      if (!s[a].finished && s[a].to < 0 && s[a].from == agents[a].goal) {
        JointState next = s;
        next[a].finished = true;
        relax(next, d, depth[s]);
      }
    }
    if (depth[s] >= horizon) continue;
    // Per agent, the choices for the next step.
    std::vector<std::vector<AgentState>> choices(n);
    for (size_t a = 0; a < n; ++a) {
      const AgentState& cur = s[a];
      if (cur.finished) {
        choices[a].push_back(cur);
        continue;
      }
      if (cur.to >= 0) {
        AgentState next = cur;
        if (++next.elapsed == next.steps) next = AgentState{cur.to, -1, 0, 0, false};
        choices[a].push_back(next);
        continue;
      }
      for (const RoadmapEdge& e : agents[a].prm->roadmap().edges(cur.from)) {
        AgentState next{cur.from, e.to, 1, e.steps, false};
        if (next.elapsed == next.steps) next = AgentState{e.to, -1, 0, 0, false};
        choices[a].push_back(next);
      }
      if (allow_wait) choices[a].push_back(cur);
    }
    std::vector<size_t> idx(n, 0);
    for (;;) {
      JointState next(n);
      for (size_t a = 0; a < n; ++a) next[a] = choices[a][idx[a]];
      // Positions during the step (`s` moving towards `next`), pair by pair,
      // with the pair's answer memoized: many joint moves share pair moves.
      bool ok = true;
      for (size_t i = 0; i < n && ok; ++i) {
        for (size_t j = i + 1; j < n && ok; ++j) {
          const auto key = std::make_tuple(i, j, s[i], next[i], s[j], next[j]);
          auto it = pair_ok.find(key);
          if (it == pair_ok.end()) {
            const auto& qi = step_configs(i, s[i], next[i]);
            const auto& qj = step_configs(j, s[j], next[j]);
            bool free = true;
            for (int k = 0; k <= 10 && free; ++k)
              free = !robots_collide(*agents[i].robot, qi[k], *agents[j].robot, qj[k]);
            it = pair_ok.emplace(key, free).first;
          }
          ok = it->second;
        }
      }
      if (ok) {
        long unfinished = 0;
        for (size_t a = 0; a < n; ++a) unfinished += s[a].finished ? 0 : 1;
        relax(next, d + (objective == Objective::kSumOfCosts ? unfinished : 1), depth[s] + 1);
      }
      size_t a = 0;
      while (a < n && ++idx[a] == choices[a].size()) idx[a++] = 0;
      if (a == n) break;
    }
  }
  return -1;
}

Scenario small_instance(int agents, uint64_t seed, int samples, Objective objective,
                        bool allow_wait) {
  std::string text = R"(
workspace:
  name: small-room
  bounds: {min: [0, 0, 0], max: [3, 3, 1]}
  obstacles: []
robot_models:
  box:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.6, 0.6, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0]
agents:
  - {id: a, model: box, start: [0.4, 1.5], goal: [2.6, 1.5]}
  - {id: b, model: box, start: [1.5, 0.4], goal: [1.5, 2.6]}
  - {id: c, model: box, start: [2.6, 2.6], goal: [0.4, 0.4]}
planner: {time_step: 0.5, roadmap: {neighbors: 5}}
)";
  Scenario sc = io::parse_scenario(text, "small-room.yaml", ".");
  sc.agents.resize(static_cast<size_t>(agents));
  sc.planner.seed = seed;
  sc.planner.roadmap_samples = samples;
  sc.planner.objective = objective;
  sc.planner.allow_wait = allow_wait;
  sc.planner.conflict_tree_limit = 200000;
  sc.planner.certify_limit = 200000;
  return sc;
}

struct Case {
  int agents;
  Objective objective;
  bool allow_wait;
};

class CbsMpOptimality : public ::testing::TestWithParam<Case> {};

TEST_P(CbsMpOptimality, MatchesExhaustiveSearchOnTheSameRoadmaps) {
  const Case c = GetParam();
  int compared = 0;
  int conflicts_seen = 0;
  for (uint64_t seed = 1; seed <= (c.agents == 2 ? 12u : 5u); ++seed) {
    const Scenario sc =
        small_instance(c.agents, seed, c.agents == 2 ? 14 : 6, c.objective, c.allow_wait);
    ASSERT_FALSE(Team::check_request(sc).has_value());
    Termination stop(60, nullptr);
    Team team(sc);
    if (team.prepare(stop, 0)) continue;  // start and goal not joined on this roadmap
    const long optimum = exhaustive_optimum(team, c.objective, c.allow_wait, 40);
    CbsMpStats stats;
    const Plan plan = query_cbs_mp(team, stop, false, &stats);
    conflicts_seen += stats.ct_expanded > 1 ? 1 : 0;
    if (optimum < 0) {
      EXPECT_NE(plan.status, Status::kSolved)
          << "seed " << seed << ": CBS-MP solved what exhaustive search could not";
      continue;
    }
    ASSERT_EQ(plan.status, Status::kSolved)
        << "seed " << seed << ": exhaustive optimum " << optimum;
    EXPECT_NEAR(plan.cost, optimum * sc.planner.time_step, 1e-9) << "seed " << seed;
    EXPECT_NEAR(plan.lower_bound, plan.cost, 1e-9);
    const ValidationReport report = validate_plan(sc, plan);
    EXPECT_FALSE(report.violation) << "seed " << seed << ": " << report.violation->message;
    ++compared;
  }
  EXPECT_GE(compared, 3) << "too few instances had connected roadmaps";
  EXPECT_GE(conflicts_seen, 1)
      << "no instance needed conflict resolution: the comparison proves little";
}

INSTANTIATE_TEST_SUITE_P(
    SmallTeams, CbsMpOptimality,
    ::testing::Values(Case{2, Objective::kSumOfCosts, false}, Case{2, Objective::kSumOfCosts, true},
                      Case{2, Objective::kMakespan, false}, Case{2, Objective::kMakespan, true},
                      Case{3, Objective::kSumOfCosts, false}, Case{3, Objective::kSumOfCosts, true},
                      Case{3, Objective::kMakespan, false}, Case{3, Objective::kMakespan, true}),
    [](const auto& param_info) {
      const Case& c = param_info.param;
      return std::to_string(c.agents) + "agents_" +
             (c.objective == Objective::kSumOfCosts ? "soc" : "makespan") +
             (c.allow_wait ? "_wait" : "_nowait");
    });

}  // namespace
}  // namespace mrmp
