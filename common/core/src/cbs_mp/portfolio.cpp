// A CBS-MP portfolio (planner.portfolio): its members' seeds, and the members
// run side by side under portfolio.h's lockstep.
#include "mrmp/core/portfolio.h"

#include <exception>
#include <thread>

#include "query.h"

namespace mrmp {

uint64_t portfolio_seed(uint64_t seed, int member) {
  if (member == 0) return seed;
  // splitmix64 of the seed offset by the member: nearby seeds and members
  // give unrelated roadmaps.
  uint64_t z = seed + static_cast<uint64_t>(member) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace cbs_mp_detail {

Plan query_portfolio(const Scenario& scenario, Team& team, const Termination& stop,
                     CbsMpStats* stats_out, const CbsMpQueryOptions& options) {
  const int members = scenario.planner.portfolio;
  PortfolioGate gate(members);
  // Members past 0: the request with its own seed (scenarios[0] is unused).
  std::vector<Scenario> scenarios(static_cast<size_t>(members), scenario);
  for (int m = 1; m < members; ++m) {
    PlannerOptions& o = scenarios[static_cast<size_t>(m)].planner;
    o.seed = portfolio_seed(scenario.planner.seed, m);
    o.threads = 1;  // so that each member's work counts are its own, run after run
    o.portfolio = 1;
  }
  std::vector<Plan> plans(static_cast<size_t>(members));
  std::vector<CbsMpStats> stats(static_cast<size_t>(members));
  std::vector<std::exception_ptr> errors(static_cast<size_t>(members));
  auto run = [&](int m) {
    const auto k = static_cast<size_t>(m);
    // Progress is member 0's until the answer is known.
    Termination own(stop, gate.abort_flag(m), m == 0 ? stop.progress() : nullptr);
    CbsMpQueryOptions q = options;
    q.portfolio = &gate;
    q.member = m;
    // The request's conflict-tree budget, shared equally.
    q.max_tree_bytes = options.max_tree_bytes / static_cast<size_t>(members);
    try {
      if (m == 0) {
        plans[k] = query_cbs_mp(team, own, true, &stats[k], q);
      } else {
        Team private_team(scenarios[k]);
        if (auto err = private_team.prepare(own)) {
          plans[k] = failed_plan(status_for_error(err->code), *err);
        } else {
          plans[k] = query_cbs_mp(private_team, own, true, &stats[k], q);
        }
      }
    } catch (...) {
      errors[k] = std::current_exception();
    }
    gate.ended(m);
  };
  std::vector<std::thread> threads;
  for (int m = 1; m < members; ++m) threads.emplace_back(run, m);
  run(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  // No answer: member 0's outcome, on the request's own roadmaps.
  const int w = std::max(gate.winner(), 0);
  const auto k = static_cast<size_t>(w);
  CbsMpStats& out = stats[k];
  out.portfolio_member = w;
  out.portfolio_wait_s = gate.waited_s(w);
  if (stats_out) *stats_out = out;
  if (w != 0) {
    // The plan's figures are its member's search and roadmaps; the request's
    // roadmaps are as member 0 left them.
    if (Progress* p = stop.progress()) {
      p->conflict_tree_nodes.store(out.ct_expanded, std::memory_order_relaxed);
      p->best_cost.store(plans[k].cost, std::memory_order_relaxed);
    }
  }
  return std::move(plans[k]);
}

}  // namespace cbs_mp_detail

}  // namespace mrmp
