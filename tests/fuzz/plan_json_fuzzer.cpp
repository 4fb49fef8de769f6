// (d) Plan JSON (common/io plan_json.h): the JSON text through
// mrmp::io::parse_plan, as load_plan reads it (strict: duplicate keys and
// depth too); anything but its PlanFileError escaping is a finding. Then what `mrmp validate` and
// the tools do with a plan that reads: validate_plan against fuzz_util.h's scenario, and
// plan_to_json, whose output must read back to the same plan.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "fuzz_util.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/io/plan_json.h"

namespace {

using namespace mrmp;

// JSON has no infinity: plan_to_json writes null for an infinite or NaN
// number, which parse_plan refuses.
bool finite_scalars(const Plan& p) {
  if (!std::isfinite(p.time_step) || !std::isfinite(p.cost) || !std::isfinite(p.lower_bound))
    return false;
  for (const AgentPath& a : p.agents)
    for (const Waypoint& w : a.waypoints)
      if (!std::isfinite(w.t)) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Plan plan;
  try {
    plan = io::parse_plan(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const io::PlanFileError&) {  // the reader's one typed error
    return 0;
  }

  const std::string text = io::plan_to_json(plan).dump(2);
  if (!finite_scalars(plan)) return 0;
  Plan again;
  try {
    again = io::parse_plan(text, "written");
  } catch (const std::exception& e) {
    fuzz::fail("plan_to_json wrote what plan_from_json refuses",
               std::string(e.what()) + "\n" + text);
  }
  std::string why;
  if (!fuzz::same_paths(plan, again, &why))
    fuzz::fail("a plan written and read back differs", why + "\n" + text);

  if (fuzz::validation_samples(plan) > 2000) return 0;  // keep an input within milliseconds
  // Never throws (issue 32): unusable input is a typed violation.
  validate_plan(fuzz::scenario(), plan);
  return 0;
}
