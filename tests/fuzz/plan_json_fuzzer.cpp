// (d) Plan JSON (common/io plan_json.h): the JSON text, as load_plan parses
// it, through mrmp::io::plan_from_json; then what `mrmp validate` and the
// tools do with a plan that reads: validate_plan against fuzz_util.h's
// scenario, and plan_to_json, whose output must read back to the same plan.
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
using nlohmann::json;

// JSON has no infinity: plan_to_json writes null for an infinite time, time
// step or cost, which plan_from_json refuses (a NaN or infinite q reads back
// as NaN, by design).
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
  const json j = json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;
  Plan plan;
  try {
    plan = io::plan_from_json(j);
  } catch (const json::exception&) {  // load_plan's two catches
    return 0;
  } catch (const std::runtime_error&) {
    return 0;
  }

  const std::string text = io::plan_to_json(plan).dump(2);
  if (!finite_scalars(plan)) return 0;
  Plan again;
  try {
    again = io::plan_from_json(json::parse(text));
  } catch (const std::exception& e) {
    fuzz::fail("plan_to_json wrote what plan_from_json refuses",
               std::string(e.what()) + "\n" + text);
  }
  std::string why;
  if (!fuzz::same_paths(plan, again, &why))
    fuzz::fail("a plan written and read back differs", why + "\n" + text);

  if (fuzz::validation_samples(plan) > 2000) return 0;  // keep an input within milliseconds
  try {
    validate_plan(fuzz::scenario(), plan);
  } catch (const std::invalid_argument&) {
    // Documented: a time step that gives no sampling step.
  }
  return 0;
}
