// The in-memory form of a scenario: workspace and robot models (configuration),
// agents and planner options (per request). Parsing lives in mrmp_io.
#pragma once

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mrmp/core/geometry.h"
#include "mrmp/core/robot_model.h"

namespace mrmp {

struct Workspace {
  std::string name;
  Aabb bounds{Vec3::Zero(), Vec3::Zero()};
  std::vector<Shape> obstacles;
};

struct Agent {
  std::string id;
  std::string model;
  Pose base;  // mounting; identity for mobile robots
  Config start;
  Config goal;
};

enum class Algorithm { kCbsMp, kCompositePrm, kDecoupledPrm };
enum class Objective { kSumOfCosts, kMakespan };

const char* to_string(Algorithm a);
const char* to_string(Objective o);
std::optional<Algorithm> algorithm_from_string(const std::string& s);
std::optional<Objective> objective_from_string(const std::string& s);

// The team's cost (or bound) `team` with one more agent's `agent` added: their
// sum, or the largest. Start from 0.
template <class T>
T add_to_team_cost(Objective o, T team, T agent) {
  return o == Objective::kSumOfCosts ? team + agent : std::max(team, agent);
}

// The largest planner.split_interval: longer than any collision between two
// robots lasts at a sensible time step.
constexpr int kMaxSplitInterval = 100000;

// The most threads a request may plan on (planner.threads).
constexpr int kMaxPlannerThreads = 64;

// Per-request options, in the spirit of rmf_traffic's Planner::Options.
struct PlannerOptions {
  Algorithm algorithm = Algorithm::kCbsMp;
  Objective objective = Objective::kSumOfCosts;
  double time_step = 0.1;
  int conflict_tree_limit = 64;
  double time_limit = 60.0;
  bool allow_wait = false;
  uint64_t seed = 1;
  // Roadmap construction (optional fields beyond docs/formats.md).
  int roadmap_samples = 200;   // initial samples per roadmap
  int growth_samples = 200;    // samples added per growth round
  int neighbors = 10;          // k of the k-nearest connection
  double suboptimality = 1.0;  // CBS-MP search phase: focal bound w >= 1 (1: plain CBS)
  // CBS-MP search phase: the low level's focal bound (ECBS), 1 <= w_ll; used
  // up to `suboptimality` (1: exact A*, the earliest arrival)
  double low_level_suboptimality = 1.0;
  int certify_limit = 256;  // CBS-MP: conflict-tree nodes spent proving optimality (0: none)
  // CBS-MP focal mode: rounds of the improvement phase after the search (0: none)
  int improve_rounds = 1;
  // CBS-MP focal mode: how many steps past a conflict's own a split's
  // constraints may reach while the two robots keep colliding (1 to
  // kMaxSplitInterval). Arms that pass one another collide for longer than
  // robots that cross (docs/benchmarks.md's Scenario II rows use 1000).
  int split_interval = 10;
  // Lazy PRM: the request's roadmap growth adds edges unchecked, and each
  // path a search finds has its unchecked edges checked before it is used
  // (see Prm::set_lazy_edges). Every plan is still made of checked edges.
  bool lazy_edges = false;
  // CBS-MP: threads a request plans on (1 to kMaxPlannerThreads). With 2 or
  // more, a split's two children are planned side by side when their agents
  // have roadmaps of their own (see Cbs::concurrent_low_level); the plan is
  // the one-thread plan. Roadmaps are built and grown that many at a time
  // (see Team::grow_agents). Not on the DDS request: the daemon plans with its
  // workspace's setting, and runs its workers' requests side by side.
  int threads = 1;
  // CBS-MP: members of a portfolio (1 to kMaxPlannerThreads), each searching
  // the request on one thread of its own and its own roadmaps: member 0 on
  // the request's, member m > 0 on private ones sampled from a seed derived
  // from `seed` and m. The members search in lockstep, counting work in
  // low-level and conflict-tree expansions, and the plan is the one found
  // with the least work (ties: the lowest member), so it is a function of
  // the request, as with one member (see portfolio.h). `threads` is then
  // unused, and the members share the request's conflict-tree memory
  // budget equally. Not on the DDS request, as threads.
  int portfolio = 1;
};

struct Scenario {
  std::string source;  // file name, for messages
  Workspace workspace;
  std::map<std::string, std::shared_ptr<const RobotModel>> robot_models;
  std::vector<Agent> agents;
  PlannerOptions planner;
};

}  // namespace mrmp
