#include "request_mapping.h"

#include <optional>

namespace mrmp::server {

namespace {

Agent agent_of(const std::string& id, const std::string& model, const std::optional<Pose>& base,
               const Config& start, const Config& goal) {
  Agent a;
  a.id = id;
  a.model = model;
  if (base) a.base = *base;
  a.start = start;
  a.goal = goal;
  return a;
}

// The request's agents: the robots of its team (by their latest goals),
// then its own, inline or from their robot's latest goal.
std::optional<WireError> add_agents(const msg::TeamRequest& r, const GoalMap& goals,
                                    MappedRequest* out) {
  Scenario& sc = out->scenario;
  auto agent_from_goal = [&](const msg::RobotGoal& g) {
    out->goal_sequences[g.robot] = g.sequence_number;
    out->from_robot_goals = true;
    return agent_of(g.robot, g.model, g.base, g.start, g.goal);
  };
  if (!r.team_id.empty()) {
    for (const auto& [key, g] : goals) {
      if (key.first == r.workspace && g.team_id == r.team_id) {
        sc.agents.push_back(agent_from_goal(g));
      }
    }
    if (sc.agents.empty()) {
      return WireError{"unknown_team",
                       "no robot of workspace '" + r.workspace +
                           "' published a goal with team_id '" + r.team_id + "'",
                       ""};
    }
  }
  for (const msg::AgentSpec& s : r.agents) {
    if (s.use_robot_goal) {
      auto it = goals.find({r.workspace, s.id});
      if (it == goals.end()) {
        return WireError{
            "unknown_robot",
            "robot '" + s.id + "' has published no goal in workspace '" + r.workspace + "'", s.id};
      }
      sc.agents.push_back(agent_from_goal(it->second));
    } else {
      sc.agents.push_back(agent_of(s.id, s.model, s.base, s.start, s.goal));
    }
  }
  return std::nullopt;
}

// Every agent has an id and one of the workspace's models; the team in the
// scenario's order.
std::optional<WireError> check_agents(const msg::TeamRequest& r, MappedRequest* out) {
  for (const Agent& a : out->scenario.agents) {
    if (a.id.empty()) return WireError{"invalid_request", "an agent has an empty id", ""};
    if (!out->scenario.robot_models.count(a.model)) {
      return WireError{"unknown_model",
                       "unknown robot model '" + a.model + "' in workspace '" + r.workspace + "'",
                       a.id};
    }
    out->robots.push_back(a.id);
  }
  return std::nullopt;
}

// The request's options over the workspace's planner defaults, through the
// option table (planner_options.h). A roadmap setting (seed, roadmap.*) may
// repeat the workspace's; one that differs is refused, because the workspace's
// roadmaps are shared and kept, and were built with its settings.
std::optional<WireError> apply_options(const msg::RequestOptions& o, PlannerOptions* planner) {
  const PlannerOptions workspace = *planner;
  if (auto e = apply_planner_options(o.values, planner)) {
    std::string message = "planner." + e->key + ": " + e->problem.message;
    return WireError{e->problem.code, std::move(message), ""};
  }
  for (const auto& [key, text] : o.values) {
    const OptionSpec* spec = find_planner_option(key);
    if (!spec || spec->scope == OptionScope::kRequest) continue;
    if (spec->get(*planner) == spec->get(workspace)) continue;
    if (spec->scope == OptionScope::kWorkspace) {
      return WireError{"invalid_option",
                       "planner." + key + " is the workspace's setting (" + spec->get(workspace) +
                           "): it sizes what one request takes of the daemon, and a request "
                           "may only repeat it",
                       ""};
    }
    return WireError{"roadmap_settings_mismatch",
                     "planner." + key + " " + spec->get(*planner) +
                         " differs from the workspace's " + spec->get(workspace) +
                         ": roadmap settings belong to the workspace, whose roadmaps are "
                         "shared and kept (apply the workspace with the settings, or leave "
                         "them out of the request)",
                     ""};
  }
  return std::nullopt;
}

}  // namespace

std::variant<MappedRequest, WireError> map_request(const msg::TeamRequest& r, const Scenario& base,
                                                   const GoalMap& goals) {
  MappedRequest out;
  Scenario& sc = out.scenario;
  sc.source = "request " + r.request_id;
  sc.workspace = base.workspace;
  sc.robot_models = base.robot_models;
  sc.planner = base.planner;
  if (auto e = add_agents(r, goals, &out)) return *e;
  if (auto e = check_agents(r, &out)) return *e;
  if (auto e = apply_options(r.options, &sc.planner)) return *e;
  return out;
}

}  // namespace mrmp::server
