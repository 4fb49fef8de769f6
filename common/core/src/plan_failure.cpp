#include "mrmp/core/plan_failure.h"

#include <utility>

namespace mrmp {

Status status_for_error(const std::string& code) {
  if (code == "infeasible" || code == "goal_collision" || code == "goal_in_collision")
    return Status::kInfeasible;
  if (code == "timeout" || code == "resource_limit") return Status::kTimeout;
  if (code == "cancelled") return Status::kCancelled;
  if (code == "internal_error") return Status::kInternalError;
  return Status::kInvalidRequest;
}

Plan failed_plan(Status status, PlanError error) {
  Plan p;
  p.status = status;
  p.error = std::move(error);
  return p;
}

}  // namespace mrmp
