// The plan memo: solved plans of earlier requests on a workspace's roadmaps,
// so that a repeated request on unchanged roadmaps is answered without a new
// search. Planning is deterministic (the same seed, inputs and roadmaps give
// the same plan), so a stored plan is exactly the plan the search would
// return again; the memo only skips the work.
//
// A plan is stored under the fingerprint of its request *after* the search:
// every planner option but the time limit, the workspace's obstacles, each
// agent's id, model, mounting, start and goal, and the exact content of every
// roadmap the team planned on (vertices, edges, samples drawn). A roadmap that
// has grown since, or was revalidated against new obstacles, changes the
// fingerprint, so the request is searched again: a memo never returns a plan
// that is not the search's answer on the current roadmaps. A stored plan is
// also checked by validate_plan before it is returned (a stale or damaged
// entry is dropped, and the request planned as if it were missing).
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "mrmp/core/plan.h"

namespace mrmp {

class Prm;
class Team;
struct PlanContext;

// Of the roadmap's vertices, edges (in adjacency order), sampler seed and
// samples drawn.
uint64_t roadmap_fingerprint(const Prm& prm);

// Of a prepared team's request (see above).
uint64_t request_fingerprint(const Team& team);

class PlanMemo {
 public:
  explicit PlanMemo(size_t capacity = 64) : capacity_(capacity) {}

  std::optional<Plan> find(uint64_t key) const;
  // Stores (or replaces) the plan for key; beyond the capacity, the entry
  // stored longest ago goes.
  void put(uint64_t key, Plan plan);
  void erase(uint64_t key);
  // Oldest first, as put() saw them.
  std::vector<std::pair<uint64_t, Plan>> entries() const;
  size_t size() const;
  // Changes with every put() and erase(): whether the memo needs saving.
  uint64_t revision() const;

 private:
  mutable std::mutex mutex_;
  size_t capacity_;
  std::list<std::pair<uint64_t, Plan>> entries_;
  uint64_t revision_ = 0;
};

// The request's plan from the memo of context.roadmaps, if context allows
// reuse, the request's fingerprint has one, and it passes validate_plan. The
// returned plan keeps its cost and lower bound; its stats are those of the
// stored search and are for the caller to replace.
std::optional<Plan> reuse_plan(const Team& team, const PlanContext& context);

// Stores a solved plan in the memo of context.roadmaps (if reuse is allowed).
void remember_plan(const Team& team, const PlanContext& context, const Plan& plan);

}  // namespace mrmp
