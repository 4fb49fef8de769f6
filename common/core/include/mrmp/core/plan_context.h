// What a request plans with beyond its scenario.
#pragma once

#include <atomic>

#include "mrmp/core/progress.h"
#include "mrmp/core/request_limits.h"
#include "mrmp/core/roadmap_set.h"

namespace mrmp {

// What a request plans with beyond its scenario: cancellation, roadmaps that
// outlive it (the daemon's) and where progress goes. All optional.
struct PlanContext {
  const std::atomic<bool>* cancel = nullptr;
  RoadmapSet* roadmaps = nullptr;  // null: private roadmaps for this request
  Progress* progress = nullptr;
  RequestLimits limits;
  // With roadmaps: answer a repeated request on unchanged roadmaps from the
  // set's plan memo instead of searching again.
  bool reuse_plans = true;
  // > 0: the request also ends, as a timeout, after this many checks of its
  // deadline: a budget in units of work for tests and benchmarks whose
  // outcome must not depend on the machine's speed (Termination).
  long work_budget = 0;
};

}  // namespace mrmp
