// Plan files (docs/formats.md "Plan") with nlohmann-json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "mrmp/core/plan.h"

namespace mrmp::io {

nlohmann::json plan_to_json(const Plan& plan);
// Throws std::runtime_error naming the field on malformed input.
Plan plan_from_json(const nlohmann::json& j);

void save_plan(const Plan& plan, const std::string& path);
Plan load_plan(const std::string& path);

}  // namespace mrmp::io
