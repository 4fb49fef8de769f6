// DecoupledPRM: prioritized planning on per-agent roadmaps. Agents are planned
// in team order; each one avoids the timed paths of the agents before it as
// moving obstacles. When an agent finds no path its roadmap grows and it tries
// again, until the deadline. Neither complete nor optimal: it is the paper's
// decoupled baseline.
#pragma once

#include <atomic>

#include "mrmp/core/plan.h"
#include "mrmp/core/scenario.h"
#include "mrmp/core/team.h"

namespace mrmp {

Plan plan_decoupled_prm(const Scenario& scenario, const std::atomic<bool>* cancel = nullptr);

// Runs the prioritized query on prepared roadmaps, growing them on failure.
Plan query_decoupled_prm(Team& team, const Termination& stop);

}  // namespace mrmp
