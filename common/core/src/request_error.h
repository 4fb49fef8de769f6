// The PlanError of a request refused or stopped while the team is checked
// or prepared. Private to the team's sources.
#pragma once

#include <string>
#include <utility>

#include "mrmp/core/plan.h"

namespace mrmp::team_detail {

inline PlanError invalid(std::string code, std::string message, std::string agent = "") {
  return PlanError{std::move(code), std::move(message), std::move(agent)};
}

}  // namespace mrmp::team_detail
