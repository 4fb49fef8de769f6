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

// The request's options over the workspace's planner defaults.
std::optional<WireError> apply_options(const msg::RequestOptions& o, PlannerOptions* planner) {
  if (!o.algorithm.empty()) {
    auto alg = algorithm_from_string(o.algorithm);
    if (!alg) {
      return WireError{"unknown_algorithm",
                       "unknown algorithm '" + o.algorithm +
                           "' (expected cbs-mp, composite-prm or decoupled-prm)",
                       ""};
    }
    planner->algorithm = *alg;
  }
  if (!o.objective.empty()) {
    auto obj = objective_from_string(o.objective);
    if (!obj) {
      return WireError{
          "unknown_objective",
          "unknown objective '" + o.objective + "' (expected sum_of_costs or makespan)", ""};
    }
    planner->objective = *obj;
  }
  if (o.time_step != 0.0) planner->time_step = o.time_step;
  planner->time_limit = o.time_limit;  // always as given; check_request refuses <= 0
  if (o.conflict_tree_limit != 0) planner->conflict_tree_limit = o.conflict_tree_limit;
  planner->seed = o.seed;
  planner->allow_wait = o.allow_wait;
  // 0: the workspace's default; anything else (NaN included) is checked by
  // check_request, which refuses a bound below 1 with invalid_option.
  if (o.suboptimality != 0.0) planner->suboptimality = o.suboptimality;
  if (o.low_level_suboptimality != 0.0)
    planner->low_level_suboptimality = o.low_level_suboptimality;
  // 0: the default; -1: none (on the wire 0 is taken for the default).
  if (o.improve_rounds < -1) {
    return WireError{"invalid_option",
                     "improve_rounds must be -1 (none), 0 (the workspace's default) or a "
                     "positive number of rounds, got " +
                         std::to_string(o.improve_rounds),
                     ""};
  }
  if (o.improve_rounds != 0)
    planner->improve_rounds = o.improve_rounds == -1 ? 0 : o.improve_rounds;
  if (o.split_interval < 0) {
    return WireError{"invalid_option",
                     "split_interval must be 0 (the workspace's default) or a positive "
                     "number of steps, got " +
                         std::to_string(o.split_interval),
                     ""};
  }
  if (o.split_interval != 0) planner->split_interval = o.split_interval;
  planner->lazy_edges = o.lazy_edges;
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
