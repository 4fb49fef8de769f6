#include "mrmp/io/plan_json.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "field_text.h"

namespace mrmp::io {

using nlohmann::json;

json plan_to_json(const Plan& plan) {
  json j;
  j["status"] = to_string(plan.status);
  j["algorithm"] = to_string(plan.algorithm);
  j["objective"] = to_string(plan.objective);
  j["time_step"] = plan.time_step;
  j["cost"] = plan.cost;
  j["lower_bound"] = plan.lower_bound;
  j["agents"] = json::array();
  for (const AgentPath& a : plan.agents) {
    json wps = json::array();
    for (const Waypoint& w : a.waypoints) {
      wps.push_back({{"t", w.t}, {"q", std::vector<double>(w.q.data(), w.q.data() + w.q.size())}});
    }
    j["agents"].push_back({{"id", a.id}, {"waypoints", wps}});
  }
  if (plan.error) {
    json e{{"code", plan.error->code}, {"message", plan.error->message}};
    if (!plan.error->agent.empty()) e["agent"] = plan.error->agent;
    j["error"] = e;
  }
  j["stats"] = {{"planning_time_s", plan.stats.planning_time_s},
                {"conflict_tree_nodes", plan.stats.conflict_tree_nodes},
                {"roadmap_growths", plan.stats.roadmap_growths},
                {"roadmap_vertices", plan.stats.roadmap_vertices},
                {"conflict_tree_generated", plan.stats.conflict_tree_generated},
                {"low_level_expansions", plan.stats.low_level_expansions},
                {"low_level_s", plan.stats.low_level_s},
                {"conflict_detection_s", plan.stats.conflict_detection_s},
                {"roadmap_growth_s", plan.stats.roadmap_growth_s},
                {"improve_s", plan.stats.improve_s}};
  if (plan.stats.portfolio_member >= 0)
    j["stats"]["portfolio_member"] = plan.stats.portfolio_member;
  if (plan.stats.first_plan_s >= 0) j["stats"]["first_plan_s"] = plan.stats.first_plan_s;
  if (plan.stats.reused) j["stats"]["reused"] = true;
  return j;
}

PlanFileError::PlanFileError(std::string file, std::string field, std::string problem)
    : std::runtime_error((file.empty() ? "" : file + ": ") + field + ": " + problem),
      file_(std::move(file)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

namespace {

using field_text::shown;
using field_text::shown_number;
constexpr auto join = field_text::join_path;
constexpr auto index = field_text::index_path;

[[noreturn]] void fail(const std::string& field, const std::string& problem) {
  throw PlanFileError("", field.empty() ? "(document)" : field, problem);
}

std::string got(const json& v) {
  return std::string("got ") + v.type_name();
}

// Reads a json value with its field path at hand, so that every error names
// the field and what was found there.
const json* optional_field(const json& obj, const char* key) {
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const json& required_field(const json& obj, const char* key, const std::string& path) {
  const json* v = optional_field(obj, key);
  if (!v) fail(join(path, key), "missing required field");
  return *v;
}

void expect_object(const json& v, const std::string& path) {
  if (!v.is_object()) fail(path, "expected an object, " + got(v));
}

void expect_array(const json& v, const std::string& path) {
  if (!v.is_array()) fail(path, "expected a list, " + got(v));
}

std::string text(const json& v, const std::string& path) {
  if (!v.is_string()) fail(path, "expected a string, " + got(v));
  return v.get_ref<const std::string&>();
}

double number(const json& v, const std::string& path) {
  if (!v.is_number()) fail(path, "expected a number, " + got(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(path, "must be finite");
  return d;
}

bool boolean(const json& v, const std::string& path) {
  if (!v.is_boolean()) fail(path, "expected true or false, " + got(v));
  return v.get<bool>();
}

// An integer that fits T: nlohmann would cast a huge number, parsed as a
// double, to T (undefined behaviour).
template <class T>
T integer(const json& v, const std::string& path) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<uint64_t>();
    if (u <= static_cast<uint64_t>(std::numeric_limits<T>::max())) return static_cast<T>(u);
  } else if (v.is_number_integer()) {
    const auto i = v.get<int64_t>();
    if (i >= std::numeric_limits<T>::min() && i <= std::numeric_limits<T>::max())
      return static_cast<T>(i);
  } else {
    fail(path, "expected a whole number, " + got(v));
  }
  fail(path, "expected an integer within range");
}

template <class T>
T count(const json& stats, const char* key, T fallback) {
  const json* v = optional_field(stats, key);
  return v ? integer<T>(*v, join("stats", key)) : fallback;
}

double seconds(const json& stats, const char* key) {
  const json* v = optional_field(stats, key);
  return v ? number(*v, join("stats", key)) : 0.0;
}

// "algorithm", by its name.
Algorithm read_algorithm(const json& a) {
  const std::string alg = text(a, "algorithm");
  for (Algorithm x : {Algorithm::kCbsMp, Algorithm::kCompositePrm, Algorithm::kDecoupledPrm}) {
    if (alg == to_string(x)) return x;
  }
  fail("algorithm",
       "unknown algorithm " + shown(alg) + " (expected cbs-mp, composite-prm or decoupled-prm)");
}

// "objective", by its name.
Objective read_objective(const json& o) {
  const std::string ob = text(o, "objective");
  if (ob == "makespan") return Objective::kMakespan;
  if (ob == "sum_of_costs") return Objective::kSumOfCosts;
  fail("objective", "unknown objective " + shown(ob) + " (expected sum_of_costs or makespan)");
}

PlanError read_error(const json& e) {
  expect_object(e, "error");
  PlanError err;
  if (const json* v = optional_field(e, "code")) err.code = text(*v, "error.code");
  if (const json* v = optional_field(e, "message")) err.message = text(*v, "error.message");
  if (const json* v = optional_field(e, "agent")) err.agent = text(*v, "error.agent");
  return err;
}

// Waypoint `w` of a path, its time within the plan's horizon.
Waypoint read_waypoint(const json& wj, const std::string& w, double time_step) {
  expect_object(wj, w);
  Waypoint wp;
  wp.t = number(required_field(wj, "t", w), join(w, "t"));
  if (std::abs(wp.t) / time_step > kMaxPlanHorizonSteps) {
    fail(join(w, "t"), "t / time_step is over the cap of " +
                           std::to_string(static_cast<long>(kMaxPlanHorizonSteps)) +
                           " time steps (the plan's horizon)");
  }
  const json& q = required_field(wj, "q", w);
  expect_array(q, join(w, "q"));
  if (q.size() > kMaxConfigurationSize)
    fail(join(w, "q"), std::to_string(q.size()) + " numbers, over the cap of " +
                           std::to_string(kMaxConfigurationSize));
  wp.q.resize(static_cast<Eigen::Index>(q.size()));
  for (size_t d = 0; d < q.size(); ++d)
    wp.q[static_cast<Eigen::Index>(d)] = number(q[d], index(join(w, "q"), d));
  return wp;
}

// The path of agent `where`; *waypoints counts the plan's waypoints so far,
// against kMaxPlanWaypoints.
AgentPath read_agent_path(const json& a, const std::string& where, double time_step,
                          size_t* waypoints) {
  expect_object(a, where);
  AgentPath ap;
  ap.id = text(required_field(a, "id", where), join(where, "id"));
  const json& wps = required_field(a, "waypoints", where);
  expect_array(wps, join(where, "waypoints"));
  *waypoints += wps.size();
  if (*waypoints > kMaxPlanWaypoints)
    fail(join(where, "waypoints"), "the plan has more than " + std::to_string(kMaxPlanWaypoints) +
                                       " waypoints (the cap, all agents together)");
  ap.waypoints.reserve(wps.size());
  for (size_t k = 0; k < wps.size(); ++k)
    ap.waypoints.push_back(read_waypoint(wps[k], index(join(where, "waypoints"), k), time_step));
  return ap;
}

std::vector<AgentPath> read_agents(const json& agents, double time_step) {
  expect_array(agents, "agents");
  if (agents.size() > kMaxPlanAgents)
    fail("agents", std::to_string(agents.size()) + " agents, over the cap of " +
                       std::to_string(kMaxPlanAgents));
  std::vector<AgentPath> out;
  size_t waypoints = 0;
  for (size_t i = 0; i < agents.size(); ++i)
    out.push_back(read_agent_path(agents[i], index("agents", i), time_step, &waypoints));
  return out;
}

void read_stats(const json& s, PlanStats* stats) {
  expect_object(s, "stats");
  stats->planning_time_s = seconds(s, "planning_time_s");
  stats->conflict_tree_nodes = count<long>(s, "conflict_tree_nodes", 0);
  stats->roadmap_growths = count<int>(s, "roadmap_growths", 0);
  stats->conflict_tree_generated = count<long>(s, "conflict_tree_generated", 0);
  stats->low_level_expansions = count<long>(s, "low_level_expansions", 0);
  stats->low_level_s = seconds(s, "low_level_s");
  stats->conflict_detection_s = seconds(s, "conflict_detection_s");
  stats->roadmap_growth_s = seconds(s, "roadmap_growth_s");
  stats->improve_s = seconds(s, "improve_s");
  stats->portfolio_member = count<int>(s, "portfolio_member", -1);
  if (optional_field(s, "first_plan_s")) stats->first_plan_s = seconds(s, "first_plan_s");
  if (const json* r = optional_field(s, "reused")) stats->reused = boolean(*r, "stats.reused");
  if (const json* v = optional_field(s, "roadmap_vertices")) {
    expect_object(*v, "stats.roadmap_vertices");
    for (const auto& [id, n] : v->items())
      stats->roadmap_vertices[id] = integer<long>(n, "stats.roadmap_vertices." + id);
  }
}

Plan read_plan(const json& j) {
  expect_object(j, "");
  Plan p;
  const std::string status = text(required_field(j, "status", ""), "status");
  auto st = status_from_string(status);
  if (!st) fail("status", "unknown status " + shown(status));
  p.status = *st;
  if (const json* a = optional_field(j, "algorithm")) p.algorithm = read_algorithm(*a);
  if (const json* o = optional_field(j, "objective")) p.objective = read_objective(*o);
  p.time_step = number(required_field(j, "time_step", ""), "time_step");
  if (p.time_step <= 0) fail("time_step", "must be positive, got " + shown_number(p.time_step));
  if (p.time_step < kMinTimeStep) {
    fail("time_step", "got " + shown_number(p.time_step) + ", below the floor of " +
                          std::string(kMinTimeStepText));
  }
  if (const json* c = optional_field(j, "cost")) p.cost = number(*c, "cost");
  if (const json* lb = optional_field(j, "lower_bound")) p.lower_bound = number(*lb, "lower_bound");
  if (const json* e = optional_field(j, "error")) p.error = read_error(*e);
  if (const json* agents = optional_field(j, "agents"))
    p.agents = read_agents(*agents, p.time_step);
  if (const json* sj = optional_field(j, "stats")) read_stats(*sj, &p.stats);
  return p;
}

// A first pass over the JSON text, on nlohmann's SAX interface and before
// the value is built: refuses a key given twice in one object and nesting
// deeper than kMaxJsonDepth, with the key path. (The parser callback of
// json::parse could do it while building, but is far slower on large plans.)
// Reads a text for the SAX pass, counting the lines it has consumed, so that
// a duplicate key can name its line (nlohmann reports no position to SAX).
class LineCountingIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;
  LineCountingIterator(const char* p, size_t* line) : p_(p), line_(line) {}
  reference operator*() const { return *p_; }
  LineCountingIterator& operator++() {
    if (*p_ == '\n') ++*line_;
    ++p_;
    return *this;
  }
  LineCountingIterator operator++(int) {
    LineCountingIterator before = *this;
    ++*this;
    return before;
  }
  bool operator==(const LineCountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const LineCountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  size_t* line_;
};

class StrictJson : public nlohmann::json_sax<json> {
 public:
  // *line: the line the reader is on (1-based), kept by LineCountingIterator.
  explicit StrictJson(const size_t* line) : line_(line) {}
  bool null() override { return scalar(); }
  bool boolean(bool) override { return scalar(); }
  bool number_integer(number_integer_t) override { return scalar(); }
  bool number_unsigned(number_unsigned_t) override { return scalar(); }
  bool number_float(number_float_t, const string_t&) override { return scalar(); }
  bool string(string_t&) override { return scalar(); }
  bool binary(binary_t&) override { return scalar(); }
  bool start_object(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Frame& top = stack_.back();
    // The key's closing quote has just been read: *line_ is the key's line.
    auto [at, added] = top.keys.emplace(k, *line_);
    if (!added) {
      fail(join(top.path, k), "duplicate key " + shown(k) + " at line " + std::to_string(*line_) +
                                  " (first at line " + std::to_string(at->second) + ")");
    }
    top.key = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    error_ = e.what();
    return false;
  }
  const std::string& error() const { return error_; }

 private:
  struct Frame {
    bool object = false;
    std::string path;
    size_t index = 0;                    // an array: the next element's
    std::map<std::string, size_t> keys;  // an object: each key and its line
    std::string key;                     // an object: the last key
  };

  bool scalar() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
    return true;
  }
  bool open(bool object) {
    std::string path;
    if (!stack_.empty()) {
      Frame& top = stack_.back();
      path = top.object ? join(top.path, top.key) : index(top.path, top.index++);
    }
    if (stack_.size() >= kMaxJsonDepth)
      fail(path, "nested more than " + std::to_string(kMaxJsonDepth) + " levels deep");
    stack_.push_back(Frame{object, std::move(path), 0, {}, ""});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  const size_t* line_;
  std::vector<Frame> stack_;
  std::string error_;
};

}  // namespace

Plan plan_from_json(const json& j) {
  try {
    return read_plan(j);
  } catch (const PlanFileError&) {
    throw;
  } catch (const json::exception& e) {
    throw PlanFileError("", "(document)", e.what());
  }
}

Plan parse_plan(const std::string& text, const std::string& source) {
  json j;
  try {
    size_t line = 1;
    StrictJson strict(&line);
    const LineCountingIterator first(text.data(), &line), last(text.data() + text.size(), &line);
    if (!json::sax_parse(first, last, &strict))
      throw PlanFileError(source, "(document)", "invalid JSON: " + strict.error());
    j = json::parse(text);
  } catch (const PlanFileError& e) {
    throw PlanFileError(source, e.field(), e.problem());
  } catch (const json::exception& e) {
    throw PlanFileError(source, "(document)", std::string("invalid JSON: ") + e.what());
  }
  try {
    return plan_from_json(j);
  } catch (const PlanFileError& e) {
    throw PlanFileError(source, e.field(), e.problem());
  } catch (const std::bad_alloc&) {
    throw PlanFileError(source, "(document)", "out of memory while reading the plan");
  } catch (const std::exception& e) {
    throw PlanFileError(source, "(document)", e.what());
  }
}

void save_plan(const Plan& plan, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write plan file " + path);
  out << plan_to_json(plan).dump(2) << "\n";
  if (!out) throw std::runtime_error("error writing plan file " + path);
}

Plan load_plan(const std::string& path, const FileLimits& limits) {
  std::string text;
  try {
    text = read_regular_file(path, limits.max_plan_bytes);
  } catch (const std::runtime_error& e) {
    throw PlanFileError(path, "(file)", std::string("cannot read plan file: ") + e.what());
  }
  return parse_plan(text, path);
}

}  // namespace mrmp::io
