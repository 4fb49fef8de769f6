// Failed plans: the status of an error code, and a plan that failed.
#pragma once

#include <string>

#include "mrmp/core/plan.h"

namespace mrmp {

// The status that goes with an error code of check_request() or prepare().
Status status_for_error(const std::string& code);

// A plan that failed with `status` for the reason in `error`.
Plan failed_plan(Status status, PlanError error);

}  // namespace mrmp
