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
Plan plan_decoupled_prm(const Scenario& scenario, const PlanContext& context);

// Runs the prioritized query on prepared roadmaps. On an agent's failure it
// grows that agent's roadmap and tries again when `grow` is set; otherwise it
// reports the failure (status timeout, code no_path_on_roadmaps).
Plan query_decoupled_prm(Team& team, const Termination& stop, bool grow = true);

}  // namespace mrmp
