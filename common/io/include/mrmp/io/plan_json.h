// Plan files (docs/formats.md "Plan") with nlohmann-json.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "mrmp/core/plan.h"
#include "mrmp/io/file_access.h"

namespace mrmp::io {

// A malformed plan: names the file (empty for a plan from memory), the field
// (a path such as "agents[1].waypoints[3].t", "(document)" for the JSON text
// as a whole, "(file)" for a file that cannot be read) and the problem.
class PlanFileError : public std::runtime_error {
 public:
  PlanFileError(std::string file, std::string field, std::string problem);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string field_;
  std::string problem_;
};

nlohmann::json plan_to_json(const Plan& plan);

// Throws PlanFileError naming the field on malformed input: a wrong type,
// a missing field, a number that is not finite, a time_step below
// kMinTimeStep, more than the caps of file_access.h (agents, waypoints,
// horizon, numbers in one q). No nlohmann exception escapes.
Plan plan_from_json(const nlohmann::json& j);

// The JSON text of a plan, strictly: a key given twice in one object and
// nesting deeper than kMaxJsonDepth are refused too. `source` names it in
// messages. Throws PlanFileError.
Plan parse_plan(const std::string& text, const std::string& source);

void save_plan(const Plan& plan, const std::string& path);

// A regular file of at most limits.max_plan_bytes, through parse_plan.
Plan load_plan(const std::string& path, const FileLimits& limits = {});

}  // namespace mrmp::io
