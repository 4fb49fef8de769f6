// Timed roadmap paths: their sub-step samples, their walks and their plan waypoints.
#pragma once

#include <string>
#include <vector>

#include "mrmp/core/plan.h"
#include "mrmp/core/roadmap.h"
#include "mrmp/core/robot_model.h"
#include "mrmp/core/space_time_search.h"

namespace mrmp {

// Configurations of a timed roadmap path at every sub-step up to its arrival.
std::vector<Config> sample_path(const Prm& prm, const std::vector<TimedState>& path, int substeps);

// The roadmap vertices a timed path visits, in order.
std::vector<int> walk_of(const std::vector<TimedState>& path);

// Converts a timed roadmap path into plan waypoints.
AgentPath to_agent_path(const std::string& id, const Prm& prm, const std::vector<TimedState>& path,
                        double time_step);

}  // namespace mrmp
