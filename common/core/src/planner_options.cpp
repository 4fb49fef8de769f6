// The planner option table (planner_options.h): one row per option, with its
// place in the document, its mode, its parser and its request-time check.
#include "mrmp/core/planner_options.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "mrmp/core/input_checks.h"
#include "mrmp/core/request_limits.h"

namespace mrmp {

namespace {

using Problem = std::optional<std::string>;

std::string number_text(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A number as a document or a request writes it (YAML's .inf and .nan
// included, so that they are refused as such).
std::optional<double> parse_number(std::string_view t, std::string* problem) {
  std::string_view body = t;
  if (!body.empty() && body.front() == '+') body.remove_prefix(1);
  const bool negative = !body.empty() && body.front() == '-';
  std::string_view magnitude = negative ? body.substr(1) : body;
  if (magnitude == ".nan" || magnitude == ".NaN" || magnitude == ".NAN" || magnitude == "nan") {
    *problem = "must be finite, got NaN";
    return std::nullopt;
  }
  if (magnitude == ".inf" || magnitude == ".Inf" || magnitude == ".INF" || magnitude == "inf") {
    *problem = "must be finite, got Inf";
    return std::nullopt;
  }
  double v = 0;
  auto r = std::from_chars(body.data(), body.data() + body.size(), v);
  if (body.empty() || r.ec != std::errc() || r.ptr != body.data() + body.size()) {
    *problem = "expected a number, got '" + std::string(t) + "'";
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    *problem = "must be finite, got " + std::string(t);
    return std::nullopt;
  }
  return v;
}

std::optional<long long> parse_whole(std::string_view t, std::string* problem) {
  std::string_view body = t;
  if (!body.empty() && body.front() == '+') body.remove_prefix(1);
  long long v = 0;
  auto r = std::from_chars(body.data(), body.data() + body.size(), v);
  if (body.empty() || r.ec != std::errc() || r.ptr != body.data() + body.size()) {
    *problem = r.ec == std::errc::result_out_of_range
                   ? "must be at most " + std::to_string(std::numeric_limits<long long>::max())
                   : "expected a whole number, got '" + std::string(t) + "'";
    return std::nullopt;
  }
  return v;
}

// A whole number in [lo, hi] into *out.
template <class T>
Problem set_whole(const std::string& text, long long lo, long long hi, T* out) {
  std::string problem;
  auto v = parse_whole(text, &problem);
  if (!v) return problem;
  if (*v < lo) return "must be at least " + std::to_string(lo) + ", got " + text;
  if (*v > hi) return "must be at most " + std::to_string(hi) + ", got " + text;
  *out = static_cast<T>(*v);
  return std::nullopt;
}

Problem set_bool(const std::string& text, bool* out) {
  if (text == "true" || text == "True" || text == "TRUE") {
    *out = true;
  } else if (text == "false" || text == "False" || text == "FALSE") {
    *out = false;
  } else {
    return "expected true or false, got '" + text + "'";
  }
  return std::nullopt;
}

constexpr long long kIntMax = std::numeric_limits<int>::max();

// The request-time check of a whole-number option: lo to the limit.
std::optional<OptionProblem> whole_in(const char* key, long value, long lo, long hi) {
  if (value < lo || value > hi) {
    return OptionProblem{"invalid_option", std::string("planner.") + key + " must be " +
                                               std::to_string(lo) + " to " + std::to_string(hi) +
                                               ", got " + std::to_string(value)};
  }
  return std::nullopt;
}

// Shorthands of the rows below.
using B = OptionBlock;
using S = OptionScope;
constexpr auto kAll = std::nullopt;
constexpr auto kFocal = PlannerMode::kFocal;
constexpr auto kExact = PlannerMode::kExact;

// The choices: mode, algorithm and objective.
void add_choice_rows(std::vector<OptionSpec>& t) {
  t.push_back({"mode", B::kPlanner, S::kRequest, kAll, "mrmp", "`exact`, `focal`, `anytime`",
               "CBS-MP's search. `exact`: CBS over the roadmaps, the plan optimal on them (with "
               "a certificate, `lower_bound` = `cost`, when it ends within its budget). `focal`: "
               "a bounded-suboptimal search (focal high and low levels, as ECBS), at most "
               "`focal.suboptimality` times the optimum on the roadmaps, much faster on large "
               "teams. `anytime`: a focal plan first (bound 1.5), then better ones (1.2, 1.05, "
               "then the exact search below the best cost) until the plan is proven optimal on "
               "the roadmaps (within `anytime.gap`) or the deadline; the answer is the best plan "
               "found, with its bound. The baselines plan the same in every mode.",
               [](const PlannerOptions& o) { return std::string(to_string(o.mode)); },
               [](const std::string& s, PlannerOptions* o) -> Problem {
                 auto m = mode_from_string(s);
                 if (!m) return "unknown mode '" + s + "' (expected exact, focal or anytime)";
                 o->mode = *m;
                 return std::nullopt;
               },
               nullptr});
  t.push_back({"algorithm", B::kPlanner, S::kRequest, kAll, "paper",
               "`cbs-mp`, `composite-prm`, `decoupled-prm`",
               "CBS-MP, or one of the paper's two baselines: CompositePRM (one roadmap in the "
               "team's joint configuration space) and DecoupledPRM (agents one at a time, each "
               "avoiding the paths of the ones before it)",
               [](const PlannerOptions& o) { return std::string(to_string(o.algorithm)); },
               [](const std::string& s, PlannerOptions* o) -> Problem {
                 auto a = algorithm_from_string(s);
                 if (!a)
                   return "unknown algorithm '" + s +
                          "' (expected cbs-mp, composite-prm or decoupled-prm)";
                 o->algorithm = *a;
                 return std::nullopt;
               },
               nullptr, "unknown_algorithm"});
  t.push_back({"objective", B::kPlanner, S::kRequest, kAll, "contract",
               "`sum_of_costs`, `makespan`",
               "what `cost` measures: the sum of the agents' arrival times, or the latest arrival",
               [](const PlannerOptions& o) { return std::string(to_string(o.objective)); },
               [](const std::string& s, PlannerOptions* o) -> Problem {
                 auto v = objective_from_string(s);
                 if (!v) return "unknown objective '" + s + "' (expected sum_of_costs or makespan)";
                 o->objective = *v;
                 return std::nullopt;
               },
               nullptr, "unknown_objective"});
}

// Time and the tree: time_step, conflict_tree_limit and time_limit.
void add_time_rows(std::vector<OptionSpec>& t) {
  static_assert(kMinTimeStep == 1e-3, "the floor's message names the value");
  t.push_back({"time_step", B::kPlanner, S::kRequest, kAll, "paper",
               "at least 0.001 (*request*: the daemon's `min_time_step`)",
               "seconds per step of the uniform time discretization",
               [](const PlannerOptions& o) { return number_text(o.time_step); },
               [](const std::string& s, PlannerOptions* o) -> Problem {
                 std::string p;
                 auto v = parse_number(s, &p);
                 if (!v) return p;
                 if (*v <= 0) return "must be positive, got " + s;
                 if (*v < kMinTimeStep) return "got " + s + ", below the floor of 1e-3 s";
                 o->time_step = *v;
                 return std::nullopt;
               },
               [](const PlannerOptions& o, const RequestLimits& l) -> std::optional<OptionProblem> {
                 if (!std::isfinite(o.time_step) || o.time_step < l.min_time_step)
                   return OptionProblem{"invalid_option", "planner.time_step must be at least " +
                                                              number_text(l.min_time_step)};
                 return std::nullopt;
               }});
  t.push_back({"conflict_tree_limit", B::kPlanner, S::kRequest, kAll, "paper",
               "whole number ≥ 1; *request*: at most 1048576",
               "conflict-tree nodes CBS-MP expands before the roadmaps of the agents in conflict "
               "grow. The limit doubles after each growth.",
               [](const PlannerOptions& o) { return std::to_string(o.conflict_tree_limit); },
               [](const std::string& s, PlannerOptions* o) {
                 return set_whole(s, 1, kIntMax, &o->conflict_tree_limit);
               },
               [](const PlannerOptions& o, const RequestLimits& l) {
                 return whole_in("conflict_tree_limit", o.conflict_tree_limit, 1,
                                 l.max_conflict_tree_limit);
               }});
  t.push_back({"time_limit", B::kPlanner, S::kRequest, kAll, "contract",
               "> 0; *request*: at most 3600",
               "seconds for the whole request, roadmaps included. Past it the plan's status is "
               "`timeout`. A request that leaves it out gets the workspace's.",
               [](const PlannerOptions& o) { return number_text(o.time_limit); },
               [](const std::string& s, PlannerOptions* o) -> Problem {
                 std::string p;
                 auto v = parse_number(s, &p);
                 if (!v) return p;
                 if (*v <= 0) return "must be positive, got " + s;
                 o->time_limit = *v;
                 return std::nullopt;
               },
               [](const PlannerOptions& o, const RequestLimits& l) -> std::optional<OptionProblem> {
                 if (!std::isfinite(o.time_limit) || o.time_limit <= 0)
                   return OptionProblem{"invalid_time_limit",
                                        "planner.time_limit must be a positive number of seconds"};
                 if (o.time_limit > l.max_time_limit)
                   return OptionProblem{"time_limit_exceeded",
                                        "planner.time_limit must be in (0, " +
                                            number_text(l.max_time_limit) + "] seconds"};
                 return std::nullopt;
               },
               "invalid_time_limit"});
}

// The rest of `planner`: allow_wait, seed, lazy_edges and threads.
void add_planner_rows(std::vector<OptionSpec>& t) {
  t.push_back({"allow_wait", B::kPlanner, S::kRequest, kAll, "paper", "`true`, `false`",
               "`false` is the paper's setting: robots keep moving along roadmap edges until they "
               "rest at their goals. `true` lets them wait in place on the way.",
               [](const PlannerOptions& o) { return std::string(o.allow_wait ? "true" : "false"); },
               [](const std::string& s, PlannerOptions* o) { return set_bool(s, &o->allow_wait); },
               nullptr});
  t.push_back({"seed", B::kPlanner, S::kRoadmap, kAll, "contract", "whole number, 0 to 2^63 − 1",
               "roadmap sampling seed. The same seed, scenario and roadmaps give the same plan.",
               [](const PlannerOptions& o) { return std::to_string(o.seed); },
               [](const std::string& s, PlannerOptions* o) {
                 return set_whole(s, 0, std::numeric_limits<long long>::max(), &o->seed);
               },
               nullptr});
  t.push_back({"lazy_edges", B::kPlanner, S::kRequest, kAll, "mrmp", "`true`, `false`",
               "Lazy PRM: roadmap growth adds edges unchecked, and each path a search returns has "
               "its edges checked before it is used. Plans still use checked edges only.",
               [](const PlannerOptions& o) { return std::string(o.lazy_edges ? "true" : "false"); },
               [](const std::string& s, PlannerOptions* o) { return set_bool(s, &o->lazy_edges); },
               nullptr});
  t.push_back({"threads", B::kPlanner, S::kWorkspace, kAll, "mrmp", "1 to 64",
               "CBS-MP: threads one request plans on. The plan is the same as with one thread.",
               [](const PlannerOptions& o) { return std::to_string(o.threads); },
               [](const std::string& s, PlannerOptions* o) {
                 return set_whole(s, 1, kMaxPlannerThreads, &o->threads);
               },
               [](const PlannerOptions& o, const RequestLimits&) {
                 return whole_in("threads", o.threads, 1, kMaxPlannerThreads);
               }});
}

// planner.roadmap.
void add_roadmap_rows(std::vector<OptionSpec>& t) {
  t.push_back({"roadmap.samples", B::kRoadmap, S::kRoadmap, kAll, "mrmp",
               "whole number ≥ 1; *request*: at most 100000",
               "samples in each agent's first roadmap",
               [](const PlannerOptions& o) { return std::to_string(o.roadmap_samples); },
               [](const std::string& s, PlannerOptions* o) {
                 return set_whole(s, 1, kIntMax, &o->roadmap_samples);
               },
               [](const PlannerOptions& o, const RequestLimits& l) {
                 return whole_in("roadmap.samples", o.roadmap_samples, 1, l.max_roadmap_samples);
               }});
  t.push_back({"roadmap.growth_samples", B::kRoadmap, S::kRoadmap, kAll, "mrmp",
               "whole number ≥ 1; *request*: at most 100000",
               "samples added to a roadmap each time it grows",
               [](const PlannerOptions& o) { return std::to_string(o.growth_samples); },
               [](const std::string& s, PlannerOptions* o) {
                 return set_whole(s, 1, kIntMax, &o->growth_samples);
               },
               [](const PlannerOptions& o, const RequestLimits& l) {
                 return whole_in("roadmap.growth_samples", o.growth_samples, 1,
                                 l.max_growth_samples);
               }});
  t.push_back({"roadmap.neighbors", B::kRoadmap, S::kRoadmap, kAll, "mrmp",
               "whole number ≥ 1; *request*: at most 64",
               "k of the k-nearest connection between roadmap samples",
               [](const PlannerOptions& o) { return std::to_string(o.neighbors); },
               [](const std::string& s, PlannerOptions* o) {
                 return set_whole(s, 1, kIntMax, &o->neighbors);
               },
               [](const PlannerOptions& o, const RequestLimits& l) {
                 return whole_in("roadmap.neighbors", o.neighbors, 1, l.max_neighbors);
               }});
}

// The modes' own: planner.focal and planner.anytime.
void add_mode_rows(std::vector<OptionSpec>& t) {
  t.push_back({"focal.suboptimality", B::kFocal, S::kRequest, kFocal, "mrmp",
               "number > 1 (default 1.1)",
               "the focal bound w: the high level takes the node with the fewest conflicts among "
               "those costing at most w times the best bound. The plan costs at most w times the "
               "optimum on the roadmaps.",
               [](const PlannerOptions& o) { return number_text(o.suboptimality); },
               [](const std::string& s, PlannerOptions* o) -> Problem {
                 std::string p;
                 auto v = parse_number(s, &p);
                 if (!v) return p;
                 if (*v <= 1.0)
                   return "must be above 1, got " + s + " (w = 1 is planner.mode: exact)";
                 o->suboptimality = *v;
                 return std::nullopt;
               },
               nullptr});
  t.push_back({"focal.low_level_suboptimality", B::kFocal, S::kRequest, kFocal, "mrmp",
               "1 to `focal.suboptimality` (default: `focal.suboptimality`)",
               "the focal bound of each agent's own search (ECBS). `1` is exact A*.",
               [](const PlannerOptions& o) { return number_text(o.low_level_suboptimality); },
               [](const std::string& s, PlannerOptions* o) -> Problem {
                 std::string p;
                 auto v = parse_number(s, &p);
                 if (!v) return p;
                 if (*v < 1.0) return "must be at least 1, got " + s;
                 o->low_level_suboptimality = *v;
                 return std::nullopt;
               },
               nullptr});
  t.push_back({"focal.improve_rounds", B::kFocal, S::kRequest, kFocal, "mrmp",
               "whole number ≥ 0; *request*: at most 1000",
               "rounds that replan late agents after the search, keeping any earlier arrival. "
               "`0`: none.",
               [](const PlannerOptions& o) { return std::to_string(o.improve_rounds); },
               [](const std::string& s, PlannerOptions* o) {
                 return set_whole(s, 0, kIntMax, &o->improve_rounds);
               },
               [](const PlannerOptions& o, const RequestLimits& l) {
                 return whole_in("focal.improve_rounds", o.improve_rounds, 0, l.max_improve_rounds);
               }});
  t.push_back({"anytime.gap", B::kAnytime, S::kRequest, PlannerMode::kAnytime, "mrmp", "number ≥ 0",
               "the search ends once `cost` ≤ (1 + gap) · `lower_bound`. `0`: when the plan is "
               "proven optimal on the roadmaps (or at the deadline).",
               [](const PlannerOptions& o) { return number_text(o.gap); },
               [](const std::string& s, PlannerOptions* o) -> Problem {
                 std::string p;
                 auto v = parse_number(s, &p);
                 if (!v) return p;
                 if (*v < 0) return "must be at least 0, got " + s;
                 o->gap = *v;
                 return std::nullopt;
               },
               nullptr});
}

// planner.experimental.
void add_experimental_rows(std::vector<OptionSpec>& t) {
  t.push_back({"experimental.certify_limit", B::kExperimental, S::kRequest, kExact, "mrmp",
               "whole number ≥ 0; *request*: at most 1048576",
               "once a plan is found, conflict-tree nodes spent looking for a cheaper one with a "
               "complete split. If that search ends within the limit, the plan is optimal on its "
               "roadmaps and `lower_bound` equals `cost`. `0`: no certificate.",
               [](const PlannerOptions& o) { return std::to_string(o.certify_limit); },
               [](const std::string& s, PlannerOptions* o) {
                 return set_whole(s, 0, kIntMax, &o->certify_limit);
               },
               [](const PlannerOptions& o, const RequestLimits& l) {
                 return whole_in("experimental.certify_limit", o.certify_limit, 0,
                                 l.max_certify_limit);
               }});
  t.push_back(
      {"experimental.split_interval", B::kExperimental, S::kRequest, kFocal, "mrmp", "1 to 100000",
       "how many steps past a conflict one split's constraints may reach while the two "
       "robots keep colliding",
       [](const PlannerOptions& o) { return std::to_string(o.split_interval); },
       [](const std::string& s, PlannerOptions* o) {
         return set_whole(s, 1, kMaxSplitInterval, &o->split_interval);
       },
       [](const PlannerOptions& o, const RequestLimits&) {
         return whole_in("experimental.split_interval", o.split_interval, 1, kMaxSplitInterval);
       }});
  t.push_back({"experimental.portfolio", B::kExperimental, S::kWorkspace, kAll, "mrmp", "1 to 64",
               "CBS-MP: members that search the request at once, each on its own roadmaps "
               "(member 0 on the request's). The plan comes from the member that needed the least "
               "work, so it is the same on every run.",
               [](const PlannerOptions& o) { return std::to_string(o.portfolio); },
               [](const std::string& s, PlannerOptions* o) {
                 return set_whole(s, 1, kMaxPlannerThreads, &o->portfolio);
               },
               [](const PlannerOptions& o, const RequestLimits&) {
                 return whole_in("experimental.portfolio", o.portfolio, 1, kMaxPlannerThreads);
               }});
}

// The rows, one group of options per function. Lambdas without captures,
// so that each row is plain data.
std::vector<OptionSpec> make_table() {
  std::vector<OptionSpec> t;
  add_choice_rows(t);
  add_time_rows(t);
  add_planner_rows(t);
  add_roadmap_rows(t);
  add_mode_rows(t);
  add_experimental_rows(t);
  return t;
}

// The other mode's options back to their defaults, on a change of mode.
void reset_for_mode(PlannerMode mode, PlannerOptions* o) {
  const PlannerOptions d;
  o->mode = mode;
  o->improve_rounds = d.improve_rounds;
  o->split_interval = d.split_interval;
  o->certify_limit = d.certify_limit;
  o->gap = d.gap;
  if (mode == PlannerMode::kFocal) {
    o->suboptimality = o->low_level_suboptimality = kDefaultFocalBound;
  } else {
    o->suboptimality = o->low_level_suboptimality = 1.0;
  }
}

std::string mode_note(const OptionSpec& spec, PlannerMode mode) {
  return std::string("used only in ") + to_string(*spec.only_mode) + " mode (planner.mode is " +
         to_string(mode) + ")";
}

}  // namespace

const char* to_string(PlannerMode m) {
  switch (m) {
    case PlannerMode::kFocal:
      return "focal";
    case PlannerMode::kAnytime:
      return "anytime";
    case PlannerMode::kExact:
      break;
  }
  return "exact";
}

std::optional<PlannerMode> mode_from_string(const std::string& s) {
  if (s == "exact") return PlannerMode::kExact;
  if (s == "focal") return PlannerMode::kFocal;
  if (s == "anytime") return PlannerMode::kAnytime;
  return std::nullopt;
}

void PlannerOptions::set_focal(double w, double w_ll) {
  mode = PlannerMode::kFocal;
  suboptimality = w;
  low_level_suboptimality = w_ll > 0 ? w_ll : w;
}

const std::vector<OptionSpec>& planner_option_table() {
  static const std::vector<OptionSpec> table = make_table();
  return table;
}

const OptionSpec* find_planner_option(std::string_view key) {
  for (const OptionSpec& s : planner_option_table()) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

std::optional<std::string_view> moved_planner_option(std::string_view old_key) {
  static const std::pair<std::string_view, std::string_view> kMoved[] = {
      {"suboptimality", "focal.suboptimality"},
      {"low_level_suboptimality", "focal.low_level_suboptimality"},
      {"improve_rounds", "focal.improve_rounds"},
      {"roadmap_samples", "roadmap.samples"},
      {"growth_samples", "roadmap.growth_samples"},
      {"neighbors", "roadmap.neighbors"},
      {"certify_limit", "experimental.certify_limit"},
      {"split_interval", "experimental.split_interval"},
      {"portfolio", "experimental.portfolio"}};
  for (const auto& [from, to] : kMoved) {
    if (from == old_key) return to;
  }
  return std::nullopt;
}

bool option_applies(const OptionSpec& spec, PlannerMode mode) {
  return !spec.only_mode || *spec.only_mode == mode;
}

std::optional<OptionError> apply_planner_options(const OptionValues& values, PlannerOptions* base) {
  for (const auto& [key, text] : values) {
    if (key != "mode") continue;
    auto m = mode_from_string(text);
    if (!m)
      return OptionError{
          key,
          {"invalid_option", "unknown mode '" + text + "' (expected exact, focal or anytime)"}};
    if (*m != base->mode) reset_for_mode(*m, base);
  }
  std::set<std::string> seen;
  for (const auto& [key, text] : values) {
    if (!seen.insert(key).second) return OptionError{key, {"invalid_option", "given twice"}};
    const OptionSpec* spec = find_planner_option(key);
    if (!spec) {
      auto moved = moved_planner_option(key);
      return OptionError{
          key,
          {"invalid_option", moved ? "unknown option: it moved to planner." + std::string(*moved)
                                   : std::string("unknown option")}};
    }
    if (!option_applies(*spec, base->mode))
      return OptionError{key, {"invalid_option", mode_note(*spec, base->mode)}};
    if (auto p = spec->set(text, base))
      return OptionError{key, {std::string(spec->value_code), *p}};
  }
  if (base->mode == PlannerMode::kFocal) {
    if (seen.count("focal.suboptimality") && !seen.count("focal.low_level_suboptimality"))
      base->low_level_suboptimality = base->suboptimality;
    if (base->low_level_suboptimality > base->suboptimality) {
      return OptionError{"focal.low_level_suboptimality",
                         {"invalid_option", "must be at most focal.suboptimality (" +
                                                number_text(base->suboptimality) + "), got " +
                                                number_text(base->low_level_suboptimality)}};
    }
  }
  return std::nullopt;
}

OptionValues planner_option_values(const PlannerOptions& o) {
  OptionValues out;
  for (const OptionSpec& s : planner_option_table()) {
    if (option_applies(s, o.mode)) out.emplace_back(std::string(s.key), s.get(o));
  }
  return out;
}

std::optional<OptionError> check_planner_options(const PlannerOptions& o,
                                                 const RequestLimits& limits) {
  for (const OptionSpec& s : planner_option_table()) {
    if (!s.check) continue;
    if (auto p = s.check(o, limits)) return OptionError{std::string(s.key), *p};
  }
  const bool w_ok = std::isfinite(o.suboptimality) && std::isfinite(o.low_level_suboptimality);
  if (o.mode != PlannerMode::kFocal && (o.suboptimality != 1.0 || o.low_level_suboptimality != 1.0))
    return OptionError{"focal.suboptimality",
                       {"invalid_option",
                        "planner.focal.suboptimality and low_level_suboptimality are used only "
                        "in focal mode (planner.mode is " +
                            std::string(to_string(o.mode)) + ")"}};
  if (o.mode == PlannerMode::kAnytime && o.portfolio > 1)
    return OptionError{
        "experimental.portfolio",
        {"invalid_option", "planner.experimental.portfolio is not used in anytime mode"}};
  if (!std::isfinite(o.gap) || o.gap < 0)
    return OptionError{"anytime.gap", {"invalid_option", "planner.anytime.gap must be at least 0"}};
  if (o.mode == PlannerMode::kFocal &&
      (!w_ok || o.suboptimality <= 1.0 || o.low_level_suboptimality < 1.0 ||
       o.low_level_suboptimality > o.suboptimality))
    return OptionError{
        "focal.suboptimality",
        {"invalid_option",
         "planner.focal.suboptimality must be above 1 and "
         "focal.low_level_suboptimality 1 to focal.suboptimality, got " +
             number_text(o.suboptimality) + " and " + number_text(o.low_level_suboptimality)}};
  return std::nullopt;
}

std::string planner_options_markdown() {
  PlannerOptions exact;
  PlannerOptions focal;
  focal.set_focal(kDefaultFocalBound);
  std::ostringstream out;
  out << "| option | default | accepted | modes | from | what |\n";
  out << "|---|---|---|---|---|---|\n";
  for (const OptionSpec& s : planner_option_table()) {
    const PlannerOptions& d = s.only_mode == PlannerMode::kFocal ? focal : exact;
    const bool stop = !s.what.empty() && s.what.back() == '.';
    out << "| `" << s.key << "` | `" << s.get(d) << "` | " << s.accepted << " | "
        << (s.only_mode ? to_string(*s.only_mode) : "all") << " | " << s.origin << " | " << s.what
        << (stop || s.scope == OptionScope::kRequest ? "" : ".")
        << (s.scope == OptionScope::kRoadmap     ? " *Roadmap setting.*"
            : s.scope == OptionScope::kWorkspace ? " *The workspace's setting.*"
                                                 : "")
        << " |\n";
  }
  return out.str();
}

}  // namespace mrmp
