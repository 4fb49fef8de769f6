#include "mrmp/core/planner.h"

#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/composite_prm.h"
#include "mrmp/core/decoupled_prm.h"

namespace mrmp {

Plan plan_team(const Scenario& scenario, const std::atomic<bool>* cancel) {
  PlanContext context;
  context.cancel = cancel;
  return plan_team(scenario, context);
}

Plan plan_team(const Scenario& scenario, const PlanContext& context) {
  switch (scenario.planner.algorithm) {
    case Algorithm::kCbsMp:
      return plan_cbs_mp(scenario, context);
    case Algorithm::kCompositePrm:
      return plan_composite_prm(scenario, context);
    case Algorithm::kDecoupledPrm:
      return plan_decoupled_prm(scenario, context);
  }
  Plan p;
  p.status = Status::kInvalidRequest;
  p.error = PlanError{"unknown_algorithm", "unknown planner.algorithm", ""};
  return p;
}

}  // namespace mrmp
