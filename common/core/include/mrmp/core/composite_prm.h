// CompositePRM: one PRM in the joint C-space of the whole team (the paper's
// coupled baseline). A joint vertex is valid when every robot is valid and no
// two robots touch; a joint edge moves every robot along its own straight
// segment over the same number of time steps, checked at tenths of a step. The
// query is Dijkstra on steps, so the plan is makespan-optimal on the joint
// roadmap; the joint space grows exponentially with the team, which is why it
// fails on large teams.
#pragma once

#include <atomic>

#include "mrmp/core/plan.h"
#include "mrmp/core/scenario.h"
#include "mrmp/core/team.h"

namespace mrmp {

Plan plan_composite_prm(const Scenario& scenario, const std::atomic<bool>* cancel = nullptr);
Plan plan_composite_prm(const Scenario& scenario, const PlanContext& context);

}  // namespace mrmp
