// A team plan: per-agent timed waypoints, status and statistics (docs/formats.md "Plan").
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mrmp/core/robot_model.h"
#include "mrmp/core/scenario.h"

namespace mrmp {

// Outcome of a request. Values are part of the public contract (plan JSON, status topic).
enum class Status { kSolved, kTimeout, kInfeasible, kInvalidRequest, kCancelled, kInternalError };

const char* to_string(Status s);
std::optional<Status> status_from_string(const std::string& s);

struct PlanError {
  std::string code;  // machine-readable, e.g. "infeasible", "invalid_start"
  std::string message;
  std::string agent;  // empty when not about one agent
};

struct Waypoint {
  double t = 0.0;
  Config q;
};

struct AgentPath {
  std::string id;
  std::vector<Waypoint> waypoints;
  double arrival_time() const { return waypoints.empty() ? 0.0 : waypoints.back().t; }
};

struct PlanStats {
  double planning_time_s = 0.0;
  long conflict_tree_nodes = 0;
  int roadmap_growths = 0;
  std::map<std::string, long> roadmap_vertices;
  // Beyond docs/formats.md's fields: where the time went.
  long conflict_tree_generated = 0;
  long low_level_expansions = 0;
  double low_level_s = 0.0;
  double conflict_detection_s = 0.0;
  double roadmap_growth_s = 0.0;
  // CBS-MP focal mode: the improvement phase after the search (improve_rounds).
  double improve_s = 0.0;
  // CBS-MP with planner.experimental.portfolio > 1: the member whose plan this is (0: the
  // request's roadmaps; see portfolio.h). -1 without a portfolio, or not
  // known (a plan memo read back from disk keeps no statistics).
  int portfolio_member = -1;
  // CBS-MP anytime mode: seconds from the request's start to its first plan
  // (-1: not anytime, or none).
  double first_plan_s = -1.0;
  // The plan came from the plan memo (plan_memo.h): a repeated request on
  // unchanged roadmaps, answered without a search.
  bool reused = false;
};

struct Plan {
  Status status = Status::kInternalError;
  Algorithm algorithm = Algorithm::kCbsMp;
  Objective objective = Objective::kSumOfCosts;
  double time_step = 0.1;
  double cost = 0.0;
  double lower_bound = 0.0;
  std::vector<AgentPath> agents;
  std::optional<PlanError> error;
  PlanStats stats;
};

}  // namespace mrmp
