#include "mrmp/core/decoupled_prm.h"

#include <chrono>

#include "mrmp/core/input_checks.h"
#include "mrmp/core/space_time_search.h"

namespace mrmp {

Plan query_decoupled_prm(Team& team, const Termination& stop, bool grow) {
  const PlannerOptions& o = team.options();
  const int sub = 10;
  TimedObstacles moving(sub);
  Plan plan;
  plan.status = Status::kSolved;
  plan.algorithm = Algorithm::kDecoupledPrm;
  plan.objective = o.objective;
  plan.time_step = o.time_step;
  int max_arrival = 0;
  for (size_t i = 0; i < team.agents().size(); ++i) {
    TeamAgent& ta = team.agents()[i];
    for (;;) {
      if (stop.stop())
        return failed_plan(stop.stop_status(), {to_string(stop.stop_status()),
                                                "deadline or cancel while planning", ta.agent->id});
      const std::shared_ptr<const StepsToGoal> steps = ta.prm->steps_to(ta.goal);
      const std::vector<int>& h = steps->steps;
      const int hold = moving.rest_step(*ta.robot, ta.prm->roadmap().vertex(ta.goal));
      // Never past kMaxPlanSteps (input_checks.h): the plan's discretization cap.
      const int max_step = static_cast<int>(std::min<long>(
          kMaxPlanSteps, std::max<long>(max_arrival, hold) +
                             4L * std::max(0, h[static_cast<size_t>(ta.start)]) + 20));
      const Prm& prm = *ta.prm;
      const SpaceTimeResult r = plan_avoiding(ta, moving, o.allow_wait, hold, max_step, stop.fn());
      if (r.found) {
        moving.add(ta.robot, sample_path(prm, r.path, sub));
        plan.agents.push_back(to_agent_path(ta.agent->id, prm, r.path, o.time_step));
        max_arrival = std::max(max_arrival, r.path.back().step);
        plan.lower_bound = add_to_team_cost(o.objective, plan.lower_bound,
                                            h[static_cast<size_t>(ta.start)] * o.time_step);
        break;
      }
      if (r.stopped && stop.stop()) continue;  // reported at the top of the loop
      if (!grow) {
        return failed_plan(
            Status::kTimeout,
            {"no_path_on_roadmaps", "no path avoiding the agents planned before it", ta.agent->id});
      }
      if (!team.grow(i, stop)) {
        PlanError e = team.resource_limit_error();
        e.agent = ta.agent->id;
        return failed_plan(Status::kTimeout, std::move(e));
      }
      ++plan.stats.roadmap_growths;
    }
  }
  for (const AgentPath& ap : plan.agents) {
    plan.cost = add_to_team_cost(o.objective, plan.cost, ap.arrival_time());
  }
  plan.stats.roadmap_vertices = team.roadmap_sizes();
  return plan;
}

Plan plan_decoupled_prm(const Scenario& scenario, const std::atomic<bool>* cancel) {
  PlanContext context;
  context.cancel = cancel;
  return plan_decoupled_prm(scenario, context);
}

Plan plan_decoupled_prm(const Scenario& scenario, const PlanContext& context) {
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](Plan p) {
    p.algorithm = Algorithm::kDecoupledPrm;
    p.objective = scenario.planner.objective;
    p.time_step = scenario.planner.time_step;
    p.stats.planning_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return p;
  };
  // The deadline runs from here: the checks and the collision world count.
  Termination stop(scenario.planner.time_limit, context.cancel, context.progress,
                   context.work_budget);
  std::shared_ptr<const CollisionWorld> world =
      context.roadmaps ? context.roadmaps->world() : nullptr;
  if (auto err = Team::check_request(scenario, context.limits, &stop, &world))
    return finish(failed_plan(status_for_error(err->code), *err));
  Team team(scenario, context.roadmaps, world);
  team.set_max_roadmap_vertices(context.limits.max_roadmap_vertices);
  if (auto err = team.prepare(stop)) {
    Plan p = failed_plan(status_for_error(err->code), *err);
    p.stats.roadmap_vertices = team.roadmap_sizes();
    return finish(p);
  }
  if (std::optional<Plan> reused = reuse_plan(team, context)) {
    reused->stats = PlanStats{};
    reused->stats.reused = true;
    reused->stats.roadmap_vertices = team.roadmap_sizes();
    return finish(*std::move(reused));
  }
  Plan p = query_decoupled_prm(team, stop);
  if (p.stats.roadmap_vertices.empty()) p.stats.roadmap_vertices = team.roadmap_sizes();
  p = finish(p);
  // After a growth the agents planned before it kept their paths from the
  // smaller roadmap, so a new search on the grown roadmaps may answer
  // differently: only a plan found without growth is the search's answer on
  // the roadmaps it leaves behind.
  if (p.stats.roadmap_growths == 0) remember_plan(team, context, p);
  return p;
}

}  // namespace mrmp
