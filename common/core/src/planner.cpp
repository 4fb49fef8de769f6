#include "mrmp/core/planner.h"

#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/composite_prm.h"
#include "mrmp/core/decoupled_prm.h"

namespace mrmp {

Plan plan_team(const Scenario& scenario, const std::atomic<bool>* cancel) {
  switch (scenario.planner.algorithm) {
    case Algorithm::kCbsMp:
      return plan_cbs_mp(scenario, cancel);
    case Algorithm::kCompositePrm:
      return plan_composite_prm(scenario, cancel);
    case Algorithm::kDecoupledPrm:
      return plan_decoupled_prm(scenario, cancel);
  }
  Plan p;
  p.status = Status::kInvalidRequest;
  p.error = PlanError{"unknown_algorithm", "unknown planner.algorithm", ""};
  return p;
}

}  // namespace mrmp
