// One entry point for the three planners, chosen by planner.algorithm.
#pragma once

#include <atomic>

#include "mrmp/core/plan.h"
#include "mrmp/core/scenario.h"
#include "mrmp/core/team.h"

namespace mrmp {

Plan plan_team(const Scenario& scenario, const std::atomic<bool>* cancel = nullptr);
Plan plan_team(const Scenario& scenario, const PlanContext& context);

}  // namespace mrmp
