// The planner's options: the struct the planners read, and the one table
// (planner_option_table) that the scenario loader and writer, the DDS request
// mapping, Team::check_request and docs/formats.md all come from. Adding an
// option means a field here, a row in planner_options.cpp and the code that
// uses it.
//
// The model, in the scenario document's words (docs/formats.md, "Planner"):
// - `planner.mode` is `exact` (CBS over the roadmaps, optimal on them, with a
//   certificate) or `focal` (ECBS-style bounded-suboptimal search).
// - Options every mode uses sit in `planner`; the focal mode's in
//   `planner.focal`; roadmap construction in `planner.roadmap` (with the
//   contract's `planner.seed`); internal budgets in `planner.experimental`.
// - An option the chosen mode ignores is an error, not silently dropped.
// - Roadmap settings belong to the workspace: a request through the daemon
//   may repeat them, and one that differs is refused (see OptionScope).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mrmp {

struct RequestLimits;

enum class Algorithm { kCbsMp, kCompositePrm, kDecoupledPrm };
enum class Objective { kSumOfCosts, kMakespan };
// CBS-MP's search: exact (plain CBS, a certificate of optimality) or focal
// (bounded-suboptimal: focal high level and low level, interval and target
// splits, the improvement phase). The baselines plan the same in both.
// anytime: a focal plan first, then better plans and a rising bound until the
// deadline or the proof (the gap closed).
enum class PlannerMode { kExact, kFocal, kAnytime };

const char* to_string(Algorithm a);
const char* to_string(Objective o);
const char* to_string(PlannerMode m);
std::optional<Algorithm> algorithm_from_string(const std::string& s);
std::optional<Objective> objective_from_string(const std::string& s);
std::optional<PlannerMode> mode_from_string(const std::string& s);

// The largest planner.experimental.split_interval: longer than any collision
// between two robots lasts at a sensible time step.
constexpr int kMaxSplitInterval = 100000;

// The most threads a request may plan on (planner.threads).
constexpr int kMaxPlannerThreads = 64;

// The focal mode's bound when a document asks for the mode and names none.
constexpr double kDefaultFocalBound = 1.1;

// Per-request options, in the spirit of rmf_traffic's Planner::Options. The
// fields are flat; the table below gives each its place in the document.
struct PlannerOptions {
  PlannerMode mode = PlannerMode::kExact;
  Algorithm algorithm = Algorithm::kCbsMp;
  Objective objective = Objective::kSumOfCosts;
  double time_step = 0.1;
  int conflict_tree_limit = 64;
  double time_limit = 60.0;
  bool allow_wait = false;
  // Roadmap settings (OptionScope::kRoadmap): the sampling seed, the first
  // roadmap's samples, the samples of each growth, k of the k-nearest
  // connection.
  uint64_t seed = 1;
  int roadmap_samples = 200;
  int growth_samples = 200;
  int neighbors = 10;
  // Focal mode: the high level's bound w > 1 (1 in exact mode) and the low
  // level's (ECBS), 1 <= w_ll <= w, by default w.
  double suboptimality = 1.0;
  double low_level_suboptimality = 1.0;
  // Focal mode: rounds of the improvement phase after the search (0: none).
  int improve_rounds = 1;
  // Anytime mode: the search ends once cost <= (1 + gap) * lower_bound (0:
  // when the plan is proven optimal on the roadmaps), or at the deadline.
  double gap = 0.0;
  // Exact mode, experimental: conflict-tree nodes spent proving optimality
  // once a plan is found (0: none).
  int certify_limit = 256;
  // Focal mode, experimental: how many steps past a conflict's own a
  // split's constraints may reach while the two robots keep colliding (1 to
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
  // (see Team::grow_agents). The daemon plans with its workspace's setting.
  int threads = 1;
  // CBS-MP, experimental: members of a portfolio (1 to kMaxPlannerThreads),
  // each searching the request on one thread of its own and its own
  // roadmaps: member 0 on the request's, member m > 0 on private ones
  // sampled from a seed derived from `seed` and m. The members search in
  // lockstep, counting work in low-level and conflict-tree expansions, and
  // the plan is the one found with the least work (ties: the lowest member),
  // so it is a function of the request, as with one member (see
  // portfolio.h). `threads` is then unused, and the members share the
  // request's conflict-tree memory budget equally.
  int portfolio = 1;

  // Switches to focal mode with bound w and low-level bound w_ll (0: w).
  void set_focal(double w, double w_ll = 0.0);
};

// Where an option sits in the document: `planner`, `planner.focal`,
// `planner.anytime`, `planner.roadmap` or `planner.experimental`.
enum class OptionBlock { kPlanner, kFocal, kAnytime, kRoadmap, kExperimental };

// Per request; a setting of the roadmaps a workspace keeps (which a request
// cannot change once they exist); or the workspace's share of the daemon
// (threads), which a request through the daemon may only repeat.
enum class OptionScope { kRequest, kRoadmap, kWorkspace };

// A problem with an option's value: the error code a request gets, and the
// message (which names the option).
struct OptionProblem {
  std::string code = "invalid_option";
  std::string message;
};

struct OptionSpec {
  std::string_view key;  // below `planner`: "time_step", "focal.suboptimality"
  OptionBlock block;
  OptionScope scope;
  std::optional<PlannerMode> only_mode;  // the one mode that uses it; nullopt: all
  std::string_view origin;               // paper | contract | mrmp
  std::string_view accepted;             // for the docs
  std::string_view what;                 // for the docs
  // The value as the document writes it.
  std::string (*get)(const PlannerOptions&);
  // Parses `text`, checks the range a file may give, and stores the value;
  // else the problem ("must be at least 1, got 0").
  std::optional<std::string> (*set)(const std::string& text, PlannerOptions*);
  // The range a request may ask for (the daemon's limits), on the struct
  // however it was made; nullptr: `set`'s range is the whole check.
  std::optional<OptionProblem> (*check)(const PlannerOptions&, const RequestLimits&);
  // The error code of a value `set` refuses.
  std::string_view value_code = "invalid_option";
};

// Every option, in the order the docs and the writer list them.
const std::vector<OptionSpec>& planner_option_table();
const OptionSpec* find_planner_option(std::string_view key);

// Where an option of an earlier format now lives ("suboptimality" →
// "focal.suboptimality"), for the message that refuses the old key.
std::optional<std::string_view> moved_planner_option(std::string_view old_key);

// Whether `spec` applies to options in `mode`.
bool option_applies(const OptionSpec& spec, PlannerMode mode);

// Option values by key (below `planner`), as a document or a request gives them.
using OptionValues = std::vector<std::pair<std::string, std::string>>;

struct OptionError {
  std::string key;  // the option at fault, below `planner` ("" for the document)
  OptionProblem problem;
};

// Applies `values` over `base` (the defaults, or a workspace's options):
// `mode` first (a change of mode resets the other mode's options to their
// defaults), then each value in order. Refuses an unknown or repeated key, a
// value out of its range and an option the resulting mode ignores. The focal
// mode's low-level bound follows `focal.suboptimality` unless `values` set it.
std::optional<OptionError> apply_planner_options(const OptionValues& values, PlannerOptions* base);

// The options that apply to `o.mode`, by key, in the table's order: what the
// scenario writer and a request for a whole scenario carry.
OptionValues planner_option_values(const PlannerOptions& o);

// The request-time checks of every option (the daemon's limits and the
// mode's invariants), the first problem found.
std::optional<OptionError> check_planner_options(const PlannerOptions& o,
                                                 const RequestLimits& limits);

// The docs' table of options (Markdown), generated from the table.
std::string planner_options_markdown();

}  // namespace mrmp
