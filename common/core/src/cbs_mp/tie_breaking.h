// The low level's tie-breaking: among equally short walks, prefer those whose
// robot bounds overlap fewer other agents' bounds at whole steps.
#pragma once

#include <vector>

#include "environment.h"

namespace mrmp::cbs_mp_detail {

// How many conflicts with the other agents' current paths the agent's
// motion u -> v has, leaving at step t0_step and taking `steps` (the
// search's `conflicts`).
class RoadmapEnvironment::ConflictCounter {
 public:
  ConflictCounter(RoadmapEnvironment& env, size_t agent, const std::vector<Path>& current);

  int operator()(int u, int v, int t0_step, int steps);

 private:
  // exact_counts_: the whole steps of the motion at which the robot touches
  // another (FCL), where the others' chunk boxes meet the motion's box grown
  // by the most any of its points moves.
  int exact_conflicts(int u, int v, int t0_step, int steps, Aabb box);
  // The steps at which `mine` overlaps another agent's step box.
  int box_conflicts(int t0_step, int steps, const Aabb& box) const;

  RoadmapEnvironment& env_;
  size_t agent_;
  const Roadmap& rm_;
  const RobotModel& model_;
  std::vector<const Path*> others_;
  // An edge's box is the union of its end vertices' boxes: coarse, but this
  // only breaks ties.
  const std::vector<Aabb>& boxes_;
  std::vector<Aabb> mine_;  // per step of the motion being counted
  bool precise_conflicts_;
};

}  // namespace mrmp::cbs_mp_detail
