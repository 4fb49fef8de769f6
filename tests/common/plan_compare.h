// The one plan comparison of the unit and service tests (header only; include
// it as "../common/plan_compare.h"): what a fixed seed promises, and what a
// daemon's answer must be to in-process planning of the same request.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mrmp/core/plan.h"

namespace mrmp::test {

// The same cost and the same agents with the same waypoints, times and
// configurations to the bit. Agents pair up by position when both plans list
// the same ids in the same order, else by id (a plan assembled from a
// daemon's per-robot messages lists them in the robots' order), which then
// must be unique. The first difference of each agent is reported.
inline ::testing::AssertionResult same_plan(const Plan& a, const Plan& b) {
  if (a.agents.size() != b.agents.size())
    return ::testing::AssertionFailure()
           << a.agents.size() << " agents against " << b.agents.size();
  std::vector<std::pair<const AgentPath*, const AgentPath*>> pairs;
  bool in_order = true;
  for (size_t i = 0; i < a.agents.size(); ++i)
    in_order = in_order && a.agents[i].id == b.agents[i].id;
  if (in_order) {
    for (size_t i = 0; i < a.agents.size(); ++i) pairs.emplace_back(&a.agents[i], &b.agents[i]);
  } else {
    std::map<std::string, const AgentPath*> by_id;
    for (const AgentPath& p : b.agents) {
      if (!by_id.emplace(p.id, &p).second)
        return ::testing::AssertionFailure() << "agent '" << p.id << "' twice in one plan";
    }
    for (const AgentPath& p : a.agents) {
      auto it = by_id.find(p.id);
      if (it == by_id.end())
        return ::testing::AssertionFailure() << "agent '" << p.id << "' only in the first plan";
      pairs.emplace_back(&p, it->second);
    }
  }
  std::ostringstream diff;
  diff.precision(17);
  for (const auto& [p, q] : pairs) {
    if (p->waypoints.size() != q->waypoints.size()) {
      diff << "\n  agent '" << p->id << "': " << p->waypoints.size() << " waypoints against "
           << q->waypoints.size();
      continue;
    }
    for (size_t k = 0; k < p->waypoints.size(); ++k) {
      const Waypoint& u = p->waypoints[k];
      const Waypoint& v = q->waypoints[k];
      if (u.t == v.t && u.q.size() == v.q.size() && u.q == v.q) continue;
      diff << "\n  agent '" << p->id << "' waypoint " << k << ": t " << u.t << " q ["
           << u.q.transpose() << "] against t " << v.t << " q [" << v.q.transpose() << "]";
      break;
    }
  }
  if (a.cost != b.cost) diff << "\n  cost " << a.cost << " against " << b.cost;
  if (!diff.str().empty()) return ::testing::AssertionFailure() << "plans differ:" << diff.str();
  return ::testing::AssertionSuccess();
}

inline void expect_same_plan(const Plan& a, const Plan& b) {
  EXPECT_TRUE(same_plan(a, b));
}

}  // namespace mrmp::test
