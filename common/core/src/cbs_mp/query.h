// The phases of a CBS-MP query, shared inside cbs_mp/: each search of the
// conflict tree, the improvement phase, and the portfolio's members.
#pragma once

#include <vector>

#include "environment.h"

namespace mrmp::cbs_mp_detail {

// A portfolio member's work so far (see portfolio.h): its low-level
// expansions and its conflict-tree expansions, with `in_query` of the running
// query's; so the work a member does is counted in units that take about
// the same time in every member. Deterministic, as the members plan on one
// thread each.
long portfolio_work(const CbsMpStats& stats, long in_query);

// One search of the conflict tree on the current roadmaps: the two-way
// split, or the complete one (`complete`), within `limit` nodes and below
// `cutoff`. `gated`: the search phase of a portfolio member waits at its gate.
// The low level's bound is `low_level` when given, else the request's (up
// to `suboptimality`).
CbsResult<RoadmapEnvironment::Path> run_query(Team& team, const Termination& stop,
                                              CbsMpStats& stats, bool complete, long limit,
                                              long cutoff, const CbsMpQueryOptions& q,
                                              double suboptimality, bool gated,
                                              double low_level = 0.0);

// The improvement phase of focal mode (improve.cpp): `paths`, planned as
// `planned`, made cheaper one agent at a time within `rounds` rounds.
void improve_plan(Team& team, const Termination& stop, int rounds,
                  std::vector<std::vector<TimedState>>& paths,
                  const std::vector<RoadmapEnvironment::Path>& planned, CbsMpStats& stats);

// Anytime mode's focal bounds: the first plan at the first, then tighter.
constexpr double kAnytimeBounds[] = {1.5, 1.2, 1.05};

// Anytime mode (query.cpp): the best plan found by the deadline, or proven
// optimal on the roadmaps (or within planner.anytime.gap) before it.
Plan query_anytime(Team& team, const Termination& stop, bool grow, CbsMpStats* stats_out,
                   const CbsMpQueryOptions& query);

// planner.experimental.portfolio > 1: the members of portfolio.h, member 0 on `team` (the
// request's roadmaps, prepared, planning on one thread) on this thread, the
// others on their own.
Plan query_portfolio(const Scenario& scenario, Team& team, const Termination& stop,
                     CbsMpStats* stats_out, const CbsMpQueryOptions& options);

}  // namespace mrmp::cbs_mp_detail
