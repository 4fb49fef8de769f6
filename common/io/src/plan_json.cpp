#include "mrmp/io/plan_json.h"

#include <fstream>
#include <limits>
#include <stdexcept>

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
  if (plan.stats.reused) j["stats"]["reused"] = true;
  return j;
}

namespace {

// An integer field of `j`: absent gives `fallback`; anything but an integer
// that fits T is an error (nlohmann would cast a huge number, parsed as a
// double, to T: undefined behaviour).
template <class T>
T count(const json& j, const char* key, T fallback) {
  if (!j.contains(key)) return fallback;
  const json& v = j[key];
  if (v.is_number_integer()) {
    if (v.is_number_unsigned()) {
      const auto u = v.get<uint64_t>();
      if (u <= static_cast<uint64_t>(std::numeric_limits<T>::max())) return static_cast<T>(u);
    } else {
      const auto i = v.get<int64_t>();
      if (i >= std::numeric_limits<T>::min() && i <= std::numeric_limits<T>::max())
        return static_cast<T>(i);
    }
  }
  throw std::runtime_error(std::string("stats.") + key + ": expected an integer within range");
}

const json& field(const json& j, const char* name, const std::string& where) {
  if (!j.is_object() || !j.contains(name))
    throw std::runtime_error(where + ": missing field '" + name + "'");
  return j.at(name);
}

double number(const json& j, const char* name, const std::string& where) {
  const json& v = field(j, name, where);
  if (!v.is_number()) throw std::runtime_error(where + "." + name + ": expected a number");
  return v.get<double>();
}

}  // namespace

Plan plan_from_json(const json& j) {
  Plan p;
  const std::string status = field(j, "status", "plan").get<std::string>();
  auto st = status_from_string(status);
  if (!st) throw std::runtime_error("plan.status: unknown status '" + status + "'");
  p.status = *st;
  const std::string alg = j.value("algorithm", "cbs-mp");
  for (Algorithm a : {Algorithm::kCbsMp, Algorithm::kCompositePrm, Algorithm::kDecoupledPrm}) {
    if (alg == to_string(a)) p.algorithm = a;
  }
  p.objective = j.value("objective", "sum_of_costs") == "makespan" ? Objective::kMakespan
                                                                   : Objective::kSumOfCosts;
  p.time_step = number(j, "time_step", "plan");
  p.cost = j.contains("cost") ? number(j, "cost", "plan") : 0.0;
  p.lower_bound = j.contains("lower_bound") ? number(j, "lower_bound", "plan") : 0.0;
  if (j.contains("error") && j["error"].is_object()) {
    p.error = PlanError{j["error"].value("code", ""), j["error"].value("message", ""),
                        j["error"].value("agent", "")};
  }
  const json& agents = j.contains("agents") ? j.at("agents") : json::array();
  if (!agents.is_array()) throw std::runtime_error("plan.agents: expected a list");
  for (size_t i = 0; i < agents.size(); ++i) {
    const std::string where = "plan.agents[" + std::to_string(i) + "]";
    AgentPath ap;
    ap.id = field(agents[i], "id", where).get<std::string>();
    const json& wps = field(agents[i], "waypoints", where);
    if (!wps.is_array()) throw std::runtime_error(where + ".waypoints: expected a list");
    for (size_t k = 0; k < wps.size(); ++k) {
      const std::string w = where + ".waypoints[" + std::to_string(k) + "]";
      Waypoint wp;
      wp.t = number(wps[k], "t", w);
      const json& q = field(wps[k], "q", w);
      if (!q.is_array()) throw std::runtime_error(w + ".q: expected a list of numbers");
      wp.q.resize(static_cast<Eigen::Index>(q.size()));
      for (size_t d = 0; d < q.size(); ++d) {
        // JSON has no NaN: nlohmann writes null for it, which we read back as NaN for the validator
        // to report.
        wp.q[static_cast<Eigen::Index>(d)] = q[d].is_number() ? q[d].get<double>() : std::nan("");
      }
      ap.waypoints.push_back(std::move(wp));
    }
    p.agents.push_back(std::move(ap));
  }
  if (j.contains("stats") && j["stats"].is_object()) {
    const json& s = j["stats"];
    p.stats.planning_time_s = s.value("planning_time_s", 0.0);
    p.stats.conflict_tree_nodes = count<long>(s, "conflict_tree_nodes", 0);
    p.stats.roadmap_growths = count<int>(s, "roadmap_growths", 0);
    p.stats.conflict_tree_generated = count<long>(s, "conflict_tree_generated", 0);
    p.stats.low_level_expansions = count<long>(s, "low_level_expansions", 0);
    p.stats.low_level_s = s.value("low_level_s", 0.0);
    p.stats.conflict_detection_s = s.value("conflict_detection_s", 0.0);
    p.stats.roadmap_growth_s = s.value("roadmap_growth_s", 0.0);
    p.stats.improve_s = s.value("improve_s", 0.0);
    p.stats.portfolio_member = count<int>(s, "portfolio_member", -1);
    p.stats.reused = s.value("reused", false);
    if (s.contains("roadmap_vertices")) {
      const json& v = s["roadmap_vertices"];
      if (!v.is_object()) throw std::runtime_error("stats.roadmap_vertices: expected an object");
      for (const auto& [id, n] : v.items())
        p.stats.roadmap_vertices[id] = count<long>(v, id.c_str(), 0);
    }
  }
  return p;
}

void save_plan(const Plan& plan, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write plan file " + path);
  out << plan_to_json(plan).dump(2) << "\n";
  if (!out) throw std::runtime_error("error writing plan file " + path);
}

Plan load_plan(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read plan file " + path);
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": invalid JSON: " + e.what());
  }
  try {
    return plan_from_json(j);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace mrmp::io
