// The query loop: the search phase with its size-limited tree and roadmap
// growth, then the certificate (or focal mode's bound and improvement).
#include "query.h"

#include <limits>
#include <optional>
#include <string>

#include "mrmp/core/cbs.h"
#include "mrmp/core/portfolio.h"

namespace mrmp {

namespace cbs_mp_detail {

long portfolio_work(const CbsMpStats& stats, long in_query) {
  return stats.low_level_expansions + stats.ct_expanded + in_query;
}

CbsResult<RoadmapEnvironment::Path> run_query(Team& team, const Termination& stop,
                                              CbsMpStats& stats, bool complete, long limit,
                                              long cutoff, const CbsMpQueryOptions& q,
                                              double suboptimality, bool gated,
                                              double low_level_bound) {
  const CbsCost cost = team.options().objective == Objective::kSumOfCosts ? CbsCost::kSumOfCosts
                                                                          : CbsCost::kMakespan;
  // The low level's focal bound: up to the search's own (a complete split,
  // the certificate, runs with none).
  const double low_level = complete ? 1.0
                           : low_level_bound > 0
                               ? std::min(suboptimality, low_level_bound)
                               : std::min(suboptimality, team.options().low_level_suboptimality);
  // Focal mode's two-way split constrains the pair's whole collision
  // interval (see first_conflict); the exact mode's search keeps the paper's
  // one step, and the complete split one sub-step.
  const int interval = !complete && suboptimality > 1.0 ? team.options().split_interval : 0;
  RoadmapEnvironment env(team, stop, stats, complete, low_level, interval,
                         q.finish_discarded_children);
  Cbs<RoadmapEnvironment> cbs(env, cost, limit, cutoff, suboptimality, q.max_tree_bytes);
  if (gated && q.portfolio) {
    cbs.set_expansion_gate([&q, &stop, &stats](long expanded) {
      return q.portfolio->proceed(q.member, portfolio_work(stats, expanded), stop.fn());
    });
  }
  auto r = cbs.search();
  stats.side_by_side += cbs.side_by_side();
  ++stats.queries;
  stats.ct_expanded += r.expanded;
  stats.ct_generated += r.generated;
  stats.weakened_splits += r.weakened;
  return r;
}

namespace {

using Found = CbsResult<RoadmapEnvironment::Path>;

// The plan a query returns, and the ways it ends without one.
class QueryPlan {
 public:
  QueryPlan(Team& team, const Termination& stop, const CbsMpStats& stats, size_t max_tree_bytes)
      : team_(team), stop_(stop), stats_(stats), max_tree_bytes_(max_tree_bytes) {
    const PlannerOptions& o = team.options();
    plan_.algorithm = Algorithm::kCbsMp;
    plan_.objective = o.objective;
    plan_.time_step = o.time_step;
  }

  Plan stopped() {
    plan_.status = stop_.stop_status();
    plan_.error =
        PlanError{to_string(plan_.status), "the deadline passed or the request was cancelled", ""};
    fill_stats();
    return plan_;
  }

  Plan out_of_memory(long lower_bound) {
    return failed(
        Status::kTimeout,
        PlanError{"memory_limit",
                  "the conflict tree reached its memory limit of " +
                      std::to_string((max_tree_bytes_ + 1023) >> 10) + " KiB without a plan",
                  ""},
        lower_bound);
  }

  // No plan, for `error`, with the bound the search left (in steps).
  Plan failed(Status status, PlanError error, long lower_bound) {
    plan_.status = status;
    plan_.error = std::move(error);
    plan_.lower_bound = static_cast<double>(lower_bound) * team_.options().time_step;
    fill_stats();
    return plan_;
  }

  // The query's answer: these paths, at `cost` (in steps), and the bound.
  Plan solved(const std::vector<std::vector<TimedState>>& paths, long cost, long lower_bound) {
    const PlannerOptions& o = team_.options();
    plan_.status = Status::kSolved;
    plan_.cost = static_cast<double>(cost) * o.time_step;
    plan_.lower_bound = static_cast<double>(std::min(lower_bound, cost)) * o.time_step;
    for (size_t a = 0; a < paths.size(); ++a) {
      const TeamAgent& ta = team_.agents()[a];
      plan_.agents.push_back(to_agent_path(ta.agent->id, *ta.prm, paths[a], o.time_step));
    }
    fill_stats();
    return plan_;
  }

 private:
  void fill_stats() {
    if (Progress* p = stop_.progress()) {
      p->conflict_tree_nodes.store(stats_.ct_expanded, std::memory_order_relaxed);
    }
    plan_.stats.conflict_tree_nodes = stats_.ct_expanded;
    plan_.stats.roadmap_growths = stats_.roadmap_growths;
    plan_.stats.roadmap_vertices = team_.roadmap_sizes();
  }

  Team& team_;
  const Termination& stop_;
  const CbsMpStats& stats_;
  size_t max_tree_bytes_;
  Plan plan_;
};

// The first query gets conflict_tree_limit nodes; each query after a growth
// gets twice as many as the one before. Growth alone can make the tree
// harder (a denser roadmap offers more near-identical alternatives to each
// conflict), and a growing limit keeps the query complete on any roadmap.
//
// The doubling counts the growths the roadmaps already hold: a request on
// roadmaps that earlier requests grew (in this process or before a restart)
// starts at their level, rather than failing at the first limit and growing
// them again, which would grow them on every repeat of the same request.
long first_tree_limit(const Team& team) {
  const PlannerOptions& o = team.options();
  int generation = 0;
  for (const TeamAgent& ta : team.agents()) {
    const uint64_t drawn = ta.prm->samples_drawn();
    const auto initial = static_cast<uint64_t>(o.roadmap_samples);
    const auto step = static_cast<uint64_t>(o.growth_samples);
    if (drawn > initial) {
      generation = std::max(generation, static_cast<int>((drawn - initial + step - 1) / step));
    }
  }
  return std::min<long>(static_cast<long>(o.conflict_tree_limit) << std::min(generation, 20),
                        1L << 24);
}

// The plan when a query that found none must end: stopped, or out of memory.
std::optional<Plan> ended_early(const Found& found, const Termination& stop, QueryPlan& out) {
  if (found.outcome == CbsOutcome::kStopped || stop.stop()) return out.stopped();
  if (found.outcome == CbsOutcome::kMemoryLimit) return out.out_of_memory(found.lower_bound);
  return std::nullopt;
}

// Without growth the two-way split's failure proves nothing: let the
// complete split search the same roadmaps. Nothing when it finds a plan.
std::optional<Plan> on_fixed_roadmaps(Team& team, const Termination& stop, CbsMpStats& stats,
                                      const CbsMpQueryOptions& query, QueryPlan& out,
                                      Found& found) {
  found = run_query(team, stop, stats, true, team.options().conflict_tree_limit,
                    std::numeric_limits<long>::max(), query, 1.0, true);
  if (found.outcome == CbsOutcome::kSolved) return std::nullopt;
  if (std::optional<Plan> ended = ended_early(found, stop, out)) return ended;
  return out.failed(
      found.outcome == CbsOutcome::kNoSolution ? Status::kInfeasible : Status::kTimeout,
      PlanError{found.outcome == CbsOutcome::kNoSolution ? "no_solution_on_roadmaps"
                                                         : "conflict_tree_limit",
                "no conflict-free plan on the current roadmaps", ""},
      found.lower_bound);
}

// The tree overflowed (or had no solution on these roadmaps): grow the
// roadmaps of the agents in conflict (all of them if none was) and query
// again; a portfolio member only while its plan could still be the answer.
// Nothing when they grew.
std::optional<Plan> grow_roadmaps(Team& team, const Termination& stop, CbsMpStats& stats,
                                  const CbsMpQueryOptions& query, QueryPlan& out,
                                  const Found& found) {
  if (query.portfolio &&
      !query.portfolio->proceed(query.member, portfolio_work(stats, 0), stop.fn()))
    return out.stopped();
  const auto g0 = Clock::now();
  std::vector<size_t> to_grow;
  for (size_t a = 0; a < team.agents().size(); ++a) {
    if (found.involved.empty() || found.involved.count(a)) to_grow.push_back(a);
  }
  if (!team.grow_agents(to_grow, stop)) {
    return out.failed(Status::kTimeout, team.resource_limit_error(), found.lower_bound);
  }
  ++stats.roadmap_growths;
  stats.roadmap_growth_s += seconds_since(g0);
  return std::nullopt;
}

// The search phase: the two-way split, the roadmaps growing between
// queries, until a query finds a plan (in `found`: nothing is returned) or
// the query must end (its plan is returned).
// `w` > 0: the focal bound, of the high and the low level, instead of the
// request's (anytime mode's first plan).
std::optional<Plan> search_phase(Team& team, const Termination& stop, bool grow, CbsMpStats& stats,
                                 const CbsMpQueryOptions& query, QueryPlan& out, Found& found,
                                 double w = 0.0) {
  for (long limit = first_tree_limit(team);; limit = std::min<long>(limit * 2, 1L << 24)) {
    found = run_query(team, stop, stats, false, limit, std::numeric_limits<long>::max(), query,
                      w > 0 ? w : team.options().suboptimality, true, w);
    if (Progress* p = stop.progress()) {
      p->conflict_tree_nodes.store(stats.ct_expanded, std::memory_order_relaxed);
    }
    if (found.outcome == CbsOutcome::kSolved) return std::nullopt;
    if (std::optional<Plan> ended = ended_early(found, stop, out)) return ended;
    if (!grow) return on_fixed_roadmaps(team, stop, stats, query, out, found);
    if (std::optional<Plan> ended = grow_roadmaps(team, stop, stats, query, out, found))
      return ended;
  }
}

// The lower bound of the plan in `found`, which the certificate may replace
// with a cheaper one.
long certify(Team& team, const Termination& stop, CbsMpStats& stats, const CbsMpQueryOptions& query,
             Found& found) {
  const PlannerOptions& o = team.options();
  long lower_bound = found.cost;
  if (o.suboptimality > 1.0) {
    // Focal mode asks for a plan, not a proof: no certificate. The bound is
    // the one every plan on these roadmaps obeys, each agent's fewest steps
    // from start to goal (summed, or the largest). A certificate of the
    // complete split raises it little on crossings and would take most of
    // the request's time.
    lower_bound = 0;
    for (const TeamAgent& ta : team.agents()) {
      const long alone = ta.prm->steps_to(ta.goal)->steps[static_cast<size_t>(ta.start)];
      lower_bound = add_to_team_cost(o.objective, lower_bound, alone);
    }
    lower_bound = std::min(lower_bound, found.cost);
  } else if (o.certify_limit > 0 && !stop.stop()) {
    auto better =
        run_query(team, stop, stats, true, o.certify_limit, found.cost, query, 1.0, false);
    if (better.outcome == CbsOutcome::kSolved) {
      found = std::move(better);
      lower_bound = found.cost;
    } else if (better.outcome != CbsOutcome::kNoSolution) {
      lower_bound = std::min(found.cost, better.lower_bound);
    }
  } else {
    lower_bound = 0;  // nothing certified
  }
  return lower_bound;
}

// The bound every plan on these roadmaps obeys: each agent's fewest steps
// from start to goal alone (summed, or the largest).
long agents_alone_bound(const Team& team) {
  long bound = 0;
  for (const TeamAgent& ta : team.agents()) {
    const long alone = ta.prm->steps_to(ta.goal)->steps[static_cast<size_t>(ta.start)];
    bound = add_to_team_cost(team.options().objective, bound, alone);
  }
  return bound;
}

// Anytime mode's best plan so far and the bound, in steps.
struct Incumbent {
  std::vector<std::vector<TimedState>> paths;
  long cost = 0;
  long lower_bound = 0;

  // Takes `found` (cheaper than the incumbent, or the first), improved.
  void take(Team& team, const Termination& stop, CbsMpStats& stats, const Found& found) {
    paths.clear();
    for (const RoadmapEnvironment::Path& p : found.paths) paths.push_back(p->states);
    improve_plan(team, stop, kAnytimeImproveRounds, paths, found.paths, stats);
    cost = 0;
    for (const std::vector<TimedState>& p : paths)
      cost = add_to_team_cost<long>(team.options().objective, cost, p.back().step);
  }
  void raise_bound(long bound) { lower_bound = std::max(lower_bound, std::min(bound, cost)); }
  bool within_gap(double gap) const {
    return static_cast<double>(cost) <= (1.0 + gap) * static_cast<double>(lower_bound) + 1e-9;
  }
  void report(const Termination& stop, double time_step) const {
    if (Progress* p = stop.progress()) {
      p->best_cost.store(static_cast<double>(cost) * time_step, std::memory_order_relaxed);
      p->lower_bound.store(static_cast<double>(lower_bound) * time_step, std::memory_order_relaxed);
    }
  }
  static constexpr int kAnytimeImproveRounds = 1;
};

// Anytime mode after its first plan: the focal search again at the tighter
// bounds, then the exact search (the complete split), each below the
// incumbent's cost, on the same roadmaps, until the gap is closed, the
// exact search proves the incumbent optimal, or the deadline.
void tighten(Team& team, const Termination& stop, CbsMpStats& stats, const CbsMpQueryOptions& query,
             Incumbent& best) {
  const PlannerOptions& o = team.options();
  const long focal_limit = static_cast<long>(o.conflict_tree_limit) * 16;
  for (double w : {kAnytimeBounds[1], kAnytimeBounds[2]}) {
    if (stop.stop() || best.within_gap(o.gap)) return;
    Found r = run_query(team, stop, stats, false, focal_limit, best.cost, query, w, false, w);
    if (r.outcome == CbsOutcome::kSolved) {
      best.take(team, stop, stats, r);
      best.report(stop, o.time_step);
    }
  }
  for (long limit = std::max<long>(o.conflict_tree_limit, 256);;
       limit = std::min<long>(limit * 2, 1L << 24)) {
    if (stop.stop() || best.within_gap(o.gap)) return;
    Found r = run_query(team, stop, stats, true, limit, best.cost, query, 1.0, false);
    if (r.outcome == CbsOutcome::kSolved) {
      best.take(team, stop, stats, r);
    } else if (r.outcome == CbsOutcome::kNoSolution) {
      best.raise_bound(best.cost);  // nothing cheaper on these roadmaps: optimal
    } else {
      best.raise_bound(r.lower_bound);
    }
    best.report(stop, o.time_step);
    if (r.outcome == CbsOutcome::kNoSolution || r.outcome == CbsOutcome::kStopped ||
        r.outcome == CbsOutcome::kMemoryLimit)
      return;
  }
}

}  // namespace

}  // namespace cbs_mp_detail

// Two phases. The search: the paper's two-way split, with the size-limited
// tree and roadmap growth, finds a plan quickly. The certificate: on the
// final roadmaps, the complete three-way split looks for a strictly cheaper
// plan, within certify_limit nodes. If it finds one, that plan is returned; if
// it exhausts the tree, the plan is optimal and lower_bound equals cost;
// otherwise lower_bound is the smallest cost it left open, a true bound.
// In focal mode (suboptimality > 1) there is no certificate, and lower_bound
// is the sum (or largest) of the agents' shortest arrivals alone.
Plan query_cbs_mp(Team& team, const Termination& stop, bool grow, CbsMpStats* stats_out,
                  const CbsMpQueryOptions& query) {
  using cbs_mp_detail::Found;
  using cbs_mp_detail::QueryPlan;
  using cbs_mp_detail::RoadmapEnvironment;
  CbsMpStats local;
  CbsMpStats& stats = stats_out ? *stats_out : local;
  const PlannerOptions& o = team.options();
  QueryPlan out(team, stop, stats, query.max_tree_bytes);
  Found found;
  if (std::optional<Plan> ended =
          cbs_mp_detail::search_phase(team, stop, grow, stats, query, out, found))
    return *std::move(ended);
  // A portfolio member's plan goes on only as the portfolio's answer.
  if (query.portfolio &&
      !query.portfolio->solved(query.member, cbs_mp_detail::portfolio_work(stats, 0), stop.fn()))
    return out.stopped();
  if (Progress* p = stop.progress()) {
    p->best_cost.store(static_cast<double>(found.cost) * o.time_step, std::memory_order_relaxed);
  }
  const long lower_bound = cbs_mp_detail::certify(team, stop, stats, query, found);
  std::vector<std::vector<TimedState>> paths;
  for (const RoadmapEnvironment::Path& p : found.paths) paths.push_back(p->states);
  long cost = found.cost;
  if (o.suboptimality > 1.0 && o.improve_rounds > 0 && !stop.stop()) {
    cbs_mp_detail::improve_plan(team, stop, o.improve_rounds, paths, found.paths, stats);
    cost = 0;
    for (const std::vector<TimedState>& p : paths) {
      cost = add_to_team_cost<long>(o.objective, cost, p.back().step);
    }
    if (Progress* p = stop.progress()) {
      p->best_cost.store(static_cast<double>(cost) * o.time_step, std::memory_order_relaxed);
    }
  }
  return out.solved(paths, cost, lower_bound);
}

namespace cbs_mp_detail {

// Anytime mode: a first plan from the focal search at the loosest bound
// (with the roadmaps growing as in the other modes), then better plans and
// a rising bound from tighten(); the answer is the best plan found, solved
// even when the deadline ended the search, with its bound.
Plan query_anytime(Team& team, const Termination& stop, bool grow, CbsMpStats* stats_out,
                   const CbsMpQueryOptions& query) {
  CbsMpStats local;
  CbsMpStats& stats = stats_out ? *stats_out : local;
  QueryPlan out(team, stop, stats, query.max_tree_bytes);
  Found found;
  const auto t0 = Clock::now();
  if (std::optional<Plan> ended =
          search_phase(team, stop, grow, stats, query, out, found, kAnytimeBounds[0]))
    return *std::move(ended);
  stats.first_plan_s = seconds_since(t0);
  Incumbent best;
  best.take(team, stop, stats, found);
  best.raise_bound(agents_alone_bound(team));
  best.report(stop, team.options().time_step);
  // The improvement ends a margin before the deadline (a second, or a tenth
  // of the time left), since one expansion of the complete split on a large
  // team takes a while: the answer must leave by the deadline.
  const auto left = stop.deadline() - Clock::now();
  const auto margin = std::min<Clock::duration>(std::chrono::seconds(1), left / 10);
  const Termination improving(stop, stop.deadline() - margin);
  tighten(team, improving, stats, query, best);
  return out.solved(best.paths, best.cost, best.lower_bound);
}

}  // namespace cbs_mp_detail

}  // namespace mrmp
