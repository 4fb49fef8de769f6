// (f) The daemon's request resolver: a team request from the wire (ids,
// agents inline or from robot goals, a team id, every option) against a fixed
// workspace and a few robot goals, through what mrmpd does before it queues
// a request: check_request_ids, map_request, then Team::check_request with
// the daemon's default limits (finiteness, dimensions, bounds, collisions of
// starts and goals, option bounds).
// Property: each step answers (a value or a typed error) and throws nothing,
// and an accepted request's agents are as many as its team.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "fuzz_util.h"
#include "mrmp/core/team.h"
#include "request_mapping.h"
#include "wire_checks.h"

namespace {

using namespace mrmp;

double value(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -1e300;
    default:
      return in.ConsumeFloatingPointInRange<double>(-20.0, 20.0);
  }
}

Config config(FuzzedDataProvider& in) {
  Config q(in.ConsumeIntegralInRange<int>(0, 7));
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = value(in);
  return q;
}

std::string id(FuzzedDataProvider& in, const std::vector<std::string>& usual) {
  if (!usual.empty() && in.ConsumeBool())
    return usual[in.ConsumeIntegralInRange<size_t>(0, usual.size() - 1)];
  return in.ConsumeRandomLengthString(70);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  const Scenario& base = fuzz::scenario();
  std::vector<std::string> models;
  for (const auto& [name, m] : base.robot_models) models.push_back(name);
  const std::vector<std::string> robots = {"r1", "r2", "r3"};
  const std::vector<std::string> teams = {"t", ""};

  server::GoalMap goals;
  const int n_goals = in.ConsumeIntegralInRange<int>(0, 3);
  for (int i = 0; i < n_goals; ++i) {
    msg::RobotGoal g;
    g.workspace = in.ConsumeBool() ? base.workspace.name : id(in, {});
    g.robot = id(in, robots);
    g.model = id(in, models);
    g.start = config(in);
    g.goal = config(in);
    g.team_id = id(in, teams);
    g.sequence_number = in.ConsumeIntegral<uint32_t>();
    goals[{g.workspace, g.robot}] = g;
  }
  msg::TeamRequest r;
  r.request_id = id(in, {"req-1"});
  r.client_id = id(in, {"", "client"});
  r.workspace = in.ConsumeBool() ? base.workspace.name : id(in, {});
  r.team_id = id(in, teams);
  const int n_agents = in.ConsumeIntegralInRange<int>(0, 4);
  for (int i = 0; i < n_agents; ++i) {
    msg::AgentSpec a;
    a.id = id(in, robots);
    a.use_robot_goal = in.ConsumeBool();
    a.model = id(in, models);
    if (in.ConsumeBool()) {
      Pose p;
      for (int k = 0; k < 3; ++k) {
        p.xyz[k] = value(in);
        p.rpy[k] = value(in);
      }
      a.base = p;
    }
    a.start = config(in);
    a.goal = config(in);
    r.agents.push_back(std::move(a));
  }
  // Options by key: each key of the option table (or an unknown or old
  // one) with a value of its kind or arbitrary text, in any number and order.
  msg::RequestOptions& o = r.options;
  const auto& table = planner_option_table();
  const int n_options = in.ConsumeIntegralInRange<int>(0, 8);
  for (int i = 0; i < n_options; ++i) {
    const size_t pick = in.ConsumeIntegralInRange<size_t>(0, table.size() + 1);
    const std::string key = pick < table.size()    ? std::string(table[pick].key)
                            : pick == table.size() ? std::string("suboptimality")
                                                   : in.ConsumeRandomLengthString(70);
    switch (in.ConsumeIntegralInRange<int>(0, 3)) {
      case 0:
        o.values.emplace_back(key, std::to_string(value(in)));
        break;
      case 1:
        o.values.emplace_back(key, std::to_string(in.ConsumeIntegral<int64_t>()));
        break;
      case 2:
        o.values.emplace_back(key, id(in, {"true", "false", "focal", "exact", "cbs-mp", "makespan",
                                           "nan", ".inf", "1e400"}));
        break;
      default:
        o.values.emplace_back(key, in.ConsumeRandomLengthString(70));
        break;
    }
  }

  try {
    if (auto e = server::check_request_ids(r)) {
      if (e->code != "invalid_identifier") fuzz::fail("check_request_ids: code", e->code);
      return 0;
    }
    if (r.workspace != base.workspace.name) return 0;  // unknown_workspace, before mapping
    auto mapped = server::map_request(r, base, goals);
    if (auto* e = std::get_if<server::WireError>(&mapped)) {
      if (e->code.empty()) fuzz::fail("map_request: an error without a code", e->message);
      return 0;
    }
    const server::MappedRequest& m = std::get<server::MappedRequest>(mapped);
    if (m.robots.size() != m.scenario.agents.size()) fuzz::fail("robots and agents differ");
    if (auto e = Team::check_request(m.scenario, RequestLimits{})) {
      if (e->code.empty()) fuzz::fail("check_request: an error without a code", e->message);
    }
  } catch (const std::exception& e) {
    fuzz::fail("the resolver threw", e.what());
  }
  return 0;
}
