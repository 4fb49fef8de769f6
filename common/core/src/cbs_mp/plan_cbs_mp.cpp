// plan_cbs_mp: a request's checks, its team and roadmaps, the plan memo, and
// the query (or the portfolio) on them.
#include "mrmp/core/plan_memo.h"
#include "query.h"

namespace mrmp {

using cbs_mp_detail::Clock;
using cbs_mp_detail::seconds_since;

Plan plan_cbs_mp(const Scenario& scenario, const std::atomic<bool>* cancel, CbsMpStats* stats_out) {
  PlanContext context;
  context.cancel = cancel;
  return plan_cbs_mp(scenario, context, stats_out);
}

Plan plan_cbs_mp(const Scenario& scenario, const PlanContext& context, CbsMpStats* stats_out) {
  const auto t0 = Clock::now();
  CbsMpStats local;
  CbsMpStats& stats = stats_out ? *stats_out : local;
  double query_start_s = 0;  // the seconds before the query, for first_plan_s
  auto finish = [&](Plan p) {
    p.algorithm = Algorithm::kCbsMp;
    p.objective = scenario.planner.objective;
    p.time_step = scenario.planner.time_step;
    p.stats.planning_time_s = seconds_since(t0);
    p.stats.conflict_tree_nodes = stats.ct_expanded;
    p.stats.conflict_tree_generated = stats.ct_generated;
    p.stats.low_level_expansions = stats.low_level_expansions;
    p.stats.low_level_s = stats.low_level_s;
    p.stats.conflict_detection_s = stats.conflict_detection_s;
    p.stats.roadmap_growth_s = stats.roadmap_growth_s;
    p.stats.roadmap_growths = stats.roadmap_growths;
    p.stats.improve_s = stats.improve_s;
    if (scenario.planner.portfolio > 1 && p.status == Status::kSolved)
      p.stats.portfolio_member = stats.portfolio_member;
    if (stats.first_plan_s >= 0) p.stats.first_plan_s = query_start_s + stats.first_plan_s;
    return p;
  };
  // The deadline runs from here: the checks and the collision world count.
  Termination stop(scenario.planner.time_limit, context.cancel, context.progress,
                   context.work_budget);
  std::shared_ptr<const CollisionWorld> world =
      context.roadmaps ? context.roadmaps->world() : nullptr;
  if (auto err = Team::check_request(scenario, context.limits, &stop, &world))
    return finish(failed_plan(status_for_error(err->code), *err));
  // A portfolio's members plan on one thread each, member 0 too, so that
  // their work counts do not depend on timing.
  const bool one_thread = scenario.planner.portfolio > 1 && scenario.planner.threads != 1;
  Scenario single;
  if (one_thread) {
    single = scenario;
    single.planner.threads = 1;
  }
  Team team(one_thread ? single : scenario, context.roadmaps, world);
  team.set_max_roadmap_vertices(context.limits.max_roadmap_vertices);
  const auto g0 = Clock::now();
  auto err = team.prepare(stop);
  stats.roadmap_growth_s += seconds_since(g0);
  if (err) {
    Plan p = failed_plan(status_for_error(err->code), *err);
    p.stats.roadmap_vertices = team.roadmap_sizes();
    return finish(p);
  }
  if (std::optional<Plan> reused = reuse_plan(team, context)) {
    // A memo kept in memory knows whose plan it was; one read from disk does not (-1).
    stats.portfolio_member = reused->stats.portfolio_member;
    reused->stats = PlanStats{};
    reused->stats.reused = true;
    reused->stats.roadmap_vertices = team.roadmap_sizes();
    return finish(*std::move(reused));
  }
  CbsMpQueryOptions query;
  query.max_tree_bytes = static_cast<size_t>(context.limits.max_tree_memory_mb * 1048576.0);
  query_start_s = seconds_since(t0);
  Plan plan = finish(scenario.planner.portfolio > 1
                         ? cbs_mp_detail::query_portfolio(scenario, team, stop, &stats, query)
                     : scenario.planner.mode == PlannerMode::kAnytime
                         ? cbs_mp_detail::query_anytime(team, stop, true, &stats, query)
                         : query_cbs_mp(team, stop, true, &stats, query));
  remember_plan(team, context, plan);
  return plan;
}

}  // namespace mrmp
