// One agent's timed walk around robots on timed paths.
#pragma once

#include "mrmp/core/roadmap.h"
#include "mrmp/core/space_time_search.h"
#include "mrmp/core/team_agent.h"
#include "mrmp/core/timed_obstacles.h"

namespace mrmp {

// The earliest-arriving timed walk of `agent` on its roadmap that touches no
// robot of `moving` at any sub-step and comes to rest at its goal no earlier
// than `goal_hold_from` (moving.rest_step of the goal); no walk arriving after
// `max_step` is returned. DecoupledPRM plans each agent this way, and CBS-MP's
// improvement phase replans one. On a lazy roadmap the walk's edges are
// checked, and the search runs again without those that fail.
SpaceTimeResult plan_avoiding(const TeamAgent& agent, const TimedObstacles& moving, bool allow_wait,
                              int goal_hold_from, int max_step, const StopFn& stop);

// A screen for plan_avoiding: the same search, with the moving robots checked
// at whole steps only, on the roadmap as it is (unchecked edges too). Either
// relaxation only lets more walks through, so false means plan_avoiding finds
// no walk either; true (or stopped) means it may.
bool may_avoid(const TeamAgent& agent, const TimedObstacles& moving, bool allow_wait,
               int goal_hold_from, int max_step, const StopFn& stop);

}  // namespace mrmp
