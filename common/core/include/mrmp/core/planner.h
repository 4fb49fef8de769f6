// One entry point for the three planners, chosen by planner.algorithm.
#pragma once

#include <atomic>

#include "mrmp/core/plan.h"
#include "mrmp/core/scenario.h"

namespace mrmp {

Plan plan_team(const Scenario& scenario, const std::atomic<bool>* cancel = nullptr);

}  // namespace mrmp
