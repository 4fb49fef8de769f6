// Conflict detection between timed team paths, as in CBS-MP: every path is
// discretized at uniform instants (tenths of a time step, the instants at which
// plans are validated), agents start together and stay at their goals, and the
// configurations at the same instant are collision-checked for every pair.
//
// Broadphase: per time step, each agent gets an AABB that contains it over the
// whole step (its AABB at the step's start, grown by the most any of its points
// can move during the step); sweep and prune along x finds the overlapping
// pairs, and only those pairs are checked at the step's sub-steps: first their
// exact AABBs at the sub-step, then the FCL narrow phase where those touch.
// The boxes are filters only (never tighter than the robots), so the answer is
// the brute-force one. A mobile robot's box is its box at the same rotation,
// translated, so boxes of robots that do not turn cost a few additions.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "mrmp/core/collision.h"

namespace mrmp {

struct TeamConflict {
  size_t i = 0;  // i < j
  size_t j = 0;
  long substep = 0;
};

class ConflictDetector {
 public:
  ConflictDetector(std::vector<std::shared_ptr<const MountedRobot>> robots,
                   int substeps_per_step = 10);
  ~ConflictDetector();
  ConflictDetector(const ConflictDetector&) = delete;
  ConflictDetector& operator=(const ConflictDetector&) = delete;

  // samples[a][k]: agent a's configuration at sub-step k, up to its arrival;
  // it stays at the last one after that. Within each step an agent moves along
  // a straight segment (roadmap edges last whole steps): the step boxes rely
  // on it. Returns the earliest conflict; ties go to the lowest (i, j).
  // When `num_conflicts` is given, the scan goes on to the end and counts
  // the agent pairs that collide at some sub-step.
  std::optional<TeamConflict> first_conflict(const std::vector<const std::vector<Config>*>& samples,
                                             long* num_conflicts = nullptr) const;

  // The same answer by checking every pair at every sub-step; for tests and benchmarks.
  std::optional<TeamConflict> first_conflict_brute_force(
      const std::vector<const std::vector<Config>*>& samples) const;

  // FCL narrow-phase calls (robots_collide) so far.
  long narrow_phase_calls() const { return narrow_calls_; }

 private:
  struct Broadphase;
  std::vector<std::shared_ptr<const MountedRobot>> robots_;
  int substeps_;
  std::unique_ptr<Broadphase> broadphase_;
  mutable long narrow_calls_ = 0;
};

}  // namespace mrmp
