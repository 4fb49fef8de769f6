#include "mrmp/core/planner.h"

#include <exception>
#include <new>
#include <string>

#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/composite_prm.h"
#include "mrmp/core/decoupled_prm.h"

namespace mrmp {

Plan plan_team(const Scenario& scenario, const std::atomic<bool>* cancel) {
  PlanContext context;
  context.cancel = cancel;
  return plan_team(scenario, context);
}

namespace {

Plan dispatch(const Scenario& scenario, const PlanContext& context) {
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

Plan failed(const Scenario& scenario, Status status, const char* code, const std::string& message) {
  Plan p;
  p.status = status;
  p.algorithm = scenario.planner.algorithm;
  p.objective = scenario.planner.objective;
  p.time_step = scenario.planner.time_step;
  p.error = PlanError{code, message, ""};
  return p;
}

}  // namespace

Plan plan_team(const Scenario& scenario, const PlanContext& context) {
  // The API boundary: whatever the planners throw ends as a failed plan.
  try {
    Plan p = dispatch(scenario, context);
    return p;
  } catch (const std::bad_alloc&) {
    return failed(scenario, Status::kInternalError, "out_of_memory",
                  "an allocation failed while planning the request");
  } catch (const std::exception& e) {
    return failed(scenario, Status::kInternalError, "internal_error",
                  std::string("planning failed: ") + e.what());
  } catch (...) {
    return failed(scenario, Status::kInternalError, "internal_error",
                  "planning failed: unknown exception");
  }
}

}  // namespace mrmp
