#include "wire_checks.h"

#include "mrmp/core/identifier.h"

namespace mrmp::server {

namespace {

std::optional<WireError> bad(std::optional<std::string> problem, const std::string& agent = "") {
  if (!problem) return std::nullopt;
  return WireError{"invalid_identifier", *problem, agent};
}

}  // namespace

std::optional<WireError> check_request_ids(const msg::TeamRequest& r) {
  if (auto e = bad(identifier_problem("request_id", r.request_id))) return e;
  if (auto e = bad(identifier_problem("client_id", r.client_id, true))) return e;
  if (auto e = bad(identifier_problem("workspace", r.workspace))) return e;
  if (auto e = bad(identifier_problem("team_id", r.team_id, true))) return e;
  for (const msg::AgentSpec& a : r.agents) {
    if (auto e = bad(identifier_problem("agent id", a.id))) return e;
    if (!a.use_robot_goal) {
      if (auto e = bad(identifier_problem("robot model", a.model), a.id)) return e;
    }
  }
  return std::nullopt;
}

std::optional<WireError> check_goal(const msg::RobotGoal& g) {
  if (auto e = bad(identifier_problem("workspace", g.workspace))) return e;
  if (auto e = bad(identifier_problem("robot", g.robot))) return e;
  if (auto e = bad(identifier_problem("robot model", g.model), g.robot)) return e;
  if (auto e = bad(identifier_problem("team_id", g.team_id, true), g.robot)) return e;
  return std::nullopt;
}

std::optional<WireError> check_cancel(const std::string& request_id, const std::string& client_id) {
  if (auto e = bad(identifier_problem("request_id", request_id))) return e;
  return bad(identifier_problem("client_id", client_id, true));
}

}  // namespace mrmp::server
