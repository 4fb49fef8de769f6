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

}  // namespace

std::variant<MappedRequest, WireError> map_request(const msg::TeamRequest& r, const Scenario& base,
                                                   const GoalMap& goals) {
  MappedRequest out;
  Scenario& sc = out.scenario;
  sc.source = "request " + r.request_id;
  sc.workspace = base.workspace;
  sc.robot_models = base.robot_models;
  sc.planner = base.planner;

  auto agent_from_goal = [&](const msg::RobotGoal& g) {
    out.goal_sequences[g.robot] = g.sequence_number;
    out.from_robot_goals = true;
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
  for (const Agent& a : sc.agents) {
    if (a.id.empty()) return WireError{"invalid_request", "an agent has an empty id", ""};
    if (!sc.robot_models.count(a.model)) {
      return WireError{"unknown_model",
                       "unknown robot model '" + a.model + "' in workspace '" + r.workspace + "'",
                       a.id};
    }
    out.robots.push_back(a.id);
  }
  const msg::RequestOptions& o = r.options;
  if (!o.algorithm.empty()) {
    auto alg = algorithm_from_string(o.algorithm);
    if (!alg) {
      return WireError{"unknown_algorithm",
                       "unknown algorithm '" + o.algorithm +
                           "' (expected cbs-mp, composite-prm or decoupled-prm)",
                       ""};
    }
    sc.planner.algorithm = *alg;
  }
  if (!o.objective.empty()) {
    auto obj = objective_from_string(o.objective);
    if (!obj) {
      return WireError{
          "unknown_objective",
          "unknown objective '" + o.objective + "' (expected sum_of_costs or makespan)", ""};
    }
    sc.planner.objective = *obj;
  }
  if (o.time_step != 0.0) sc.planner.time_step = o.time_step;
  sc.planner.time_limit = o.time_limit;  // always as given; check_request refuses <= 0
  if (o.conflict_tree_limit != 0) sc.planner.conflict_tree_limit = o.conflict_tree_limit;
  sc.planner.seed = o.seed;
  sc.planner.allow_wait = o.allow_wait;
  // 0: the workspace's default; anything else (NaN included) is checked by
  // check_request, which refuses a bound below 1 with invalid_option.
  if (o.suboptimality != 0.0) sc.planner.suboptimality = o.suboptimality;
  if (o.low_level_suboptimality != 0.0)
    sc.planner.low_level_suboptimality = o.low_level_suboptimality;
  // 0: the default; -1: none (on the wire 0 is taken for the default).
  if (o.improve_rounds < -1) {
    return WireError{"invalid_option",
                     "improve_rounds must be -1 (none), 0 (the workspace's default) or a "
                     "positive number of rounds, got " +
                         std::to_string(o.improve_rounds),
                     ""};
  }
  if (o.improve_rounds != 0)
    sc.planner.improve_rounds = o.improve_rounds == -1 ? 0 : o.improve_rounds;
  if (o.split_interval < 0) {
    return WireError{"invalid_option",
                     "split_interval must be 0 (the workspace's default) or a positive "
                     "number of steps, got " +
                         std::to_string(o.split_interval),
                     ""};
  }
  if (o.split_interval != 0) sc.planner.split_interval = o.split_interval;
  sc.planner.lazy_edges = o.lazy_edges;
  return out;
}

}  // namespace mrmp::server
