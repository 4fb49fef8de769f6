// CBS-MP (Solis, Sandström, Motes, Amato): Conflict-Based Search on per-agent
// roadmaps, with a size-limited conflict tree that triggers roadmap growth.
//
// What the answer is optimal over. For the current roadmaps, the set of team
// plans in which every agent follows a timed roadmap walk from its start vertex
// at step 0 (edges take their whole number of steps; vertices may be revisited;
// one-step waits in place only when allow_wait is set), ends at its goal vertex
// and stays there, and no two robots touch at any tenth of a time step. The
// low level returns, per agent, the earliest-arriving walk that obeys its
// constraints; the high level explores the conflict tree lowest cost first.
//
// The size-limited conflict tree: a query that expands conflict_tree_limit
// nodes stops, the roadmaps of the agents in conflict grow, and the query runs
// again with twice the limit (see query_cbs_mp).
//
// Conflicts and constraints follow the paper, at sub-step resolution: a
// conflict is two agents whose configurations p_i, p_j collide at the same
// sub-step k (a tenth of a time step), and it yields the constraints
// (i, k, p_j) and (j, k, p_i): agent i must not touch agent j's configuration
// at k. The low level checks a constraint only on the edges that span k. Those
// two children alone can miss the optimum (a plan where, at k, i touches p_j
// and j touches p_i while the two robots are apart lies in neither), so a
// third child holds exactly those plans; it is planned lazily, only when the
// search reaches its parent's cost. Checking at tenths of a step, the instants
// at which plans are validated, is how a solved plan is guaranteed to pass
// `mrmp validate` (edges are checked against obstacles at those instants too).
#pragma once

#include <atomic>
#include <memory>

#include "mrmp/core/plan.h"
#include "mrmp/core/scenario.h"
#include "mrmp/core/team.h"

namespace mrmp {

struct CbsMpStats {
  long ct_expanded = 0;
  long ct_generated = 0;
  long low_level_expansions = 0;
  long low_level_calls = 0;
  double low_level_s = 0;
  double conflict_detection_s = 0;
  double roadmap_growth_s = 0;
  int roadmap_growths = 0;
  int queries = 0;
  long weakened_splits = 0;  // conflicts split again with a shorter interval (see cbs.h)
  long touch_calls = 0;      // low-level calls for the third (lazy) child
  long touch_expansions = 0;
  long touch_found = 0;
  // Lazy roadmaps: low-level walks found again because an edge of theirs failed its check.
  long lazy_replans = 0;
  long target_splits = 0;  // conflicts with a robot resting at its goal (see first_conflict)
  // Focal mode's improvement phase (see query_cbs_mp): replans tried, and
  // those that arrived earlier and were kept.
  long improve_calls = 0;
  long improved_paths = 0;
  long improve_screened = 0;        // replans the whole-step screen proved needless
  long side_by_side = 0;            // children planned beside their sibling (planner.threads)
  long side_by_side_discarded = 0;  // those thrown away (their sibling was kept alone)
  long edges_restored = 0;          // lazy edges the discarded ones had removed, put back
  double improve_s = 0;
  // planner.experimental.portfolio: the member whose plan this is, and the seconds it
  // waited for the others in the lockstep.
  int portfolio_member = 0;
  double portfolio_wait_s = 0;
  // Anytime mode: seconds from the query's start to its first plan (-1: none).
  double first_plan_s = -1;
};

Plan plan_cbs_mp(const Scenario& scenario, const std::atomic<bool>* cancel = nullptr,
                 CbsMpStats* stats = nullptr);
Plan plan_cbs_mp(const Scenario& scenario, const PlanContext& context, CbsMpStats* stats = nullptr);

class PortfolioGate;

// The seed of a portfolio member's roadmaps (planner.portfolio): the
// request's for member 0.
uint64_t portfolio_seed(uint64_t seed, int member);

constexpr size_t kDefaultTreeBytes = size_t{2048} << 20;
struct CbsMpQueryOptions {
  // Each conflict tree holds at most this much (see Cbs); past it the plan
  // fails with `memory_limit`.
  size_t max_tree_bytes = kDefaultTreeBytes;
  // For tests: a child planned beside its sibling (planner.threads) and then
  // thrown away runs to its end instead of being stopped, so that what it
  // did to lazy roadmaps, and the undoing of it, does not depend on timing.
  // The plan is the same either way; only the time spent differs.
  bool finish_discarded_children = false;
  // A portfolio member's lockstep (see portfolio.h), and which member: the
  // search phase waits at the gate before each expansion and growth, and a
  // plan it finds is returned only when it is the portfolio's answer.
  PortfolioGate* portfolio = nullptr;
  int member = 0;
};

// The query on prepared roadmaps; grows them on conflict-tree overflow when
// `grow` is set, else returns the single query's outcome.
Plan query_cbs_mp(Team& team, const Termination& stop, bool grow, CbsMpStats* stats,
                  const CbsMpQueryOptions& options = {});

}  // namespace mrmp
