// A team planning problem prepared for the planners: the collision world,
// each agent's mounted robot, checkers and roadmap (planning_team.h), with
// the request's limits, deadline and context, and the timed paths and moving
// obstacles the planners share.
#pragma once

// One header per concept; this one includes them all, and the headers it
// always included, for code that relies on them.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mrmp/core/collision.h"
#include "mrmp/core/input_checks.h"
#include "mrmp/core/plan.h"
#include "mrmp/core/plan_avoiding.h"
#include "mrmp/core/plan_context.h"
#include "mrmp/core/plan_failure.h"
#include "mrmp/core/plan_memo.h"
#include "mrmp/core/planning_team.h"
#include "mrmp/core/progress.h"
#include "mrmp/core/request_limits.h"
#include "mrmp/core/roadmap.h"
#include "mrmp/core/roadmap_set.h"
#include "mrmp/core/scenario.h"
#include "mrmp/core/space_time_search.h"
#include "mrmp/core/team_agent.h"
#include "mrmp/core/termination.h"
#include "mrmp/core/timed_obstacles.h"
#include "mrmp/core/timed_path.h"
