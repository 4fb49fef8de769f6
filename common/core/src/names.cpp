#include "mrmp/core/plan.h"
#include "mrmp/core/scenario.h"

namespace mrmp {

const char* to_string(Algorithm a) {
  switch (a) {
    case Algorithm::kCbsMp:
      return "cbs-mp";
    case Algorithm::kCompositePrm:
      return "composite-prm";
    case Algorithm::kDecoupledPrm:
      return "decoupled-prm";
  }
  return "?";
}

const char* to_string(Objective o) {
  return o == Objective::kSumOfCosts ? "sum_of_costs" : "makespan";
}

std::optional<Algorithm> algorithm_from_string(const std::string& s) {
  for (Algorithm a : {Algorithm::kCbsMp, Algorithm::kCompositePrm, Algorithm::kDecoupledPrm}) {
    if (s == to_string(a)) return a;
  }
  return std::nullopt;
}

std::optional<Objective> objective_from_string(const std::string& s) {
  for (Objective o : {Objective::kSumOfCosts, Objective::kMakespan}) {
    if (s == to_string(o)) return o;
  }
  return std::nullopt;
}

const char* to_string(Status s) {
  switch (s) {
    case Status::kSolved:
      return "solved";
    case Status::kTimeout:
      return "timeout";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kInvalidRequest:
      return "invalid_request";
    case Status::kCancelled:
      return "cancelled";
    case Status::kInternalError:
      return "internal_error";
  }
  return "?";
}

std::optional<Status> status_from_string(const std::string& s) {
  for (Status st : {Status::kSolved, Status::kTimeout, Status::kInfeasible, Status::kInvalidRequest,
                    Status::kCancelled, Status::kInternalError}) {
    if (s == to_string(st)) return st;
  }
  return std::nullopt;
}

}  // namespace mrmp
