// Conflict detection between timed team paths, as in CBS-MP: every path is
// discretized at uniform instants (tenths of a time step, the instants at which
// plans are validated), agents start together and stay at their goals, and the
// configurations at the same instant are collision-checked for every pair.
//
// Broadphase: per time step, each agent gets an AABB that contains it over the
// whole step (its AABB at the step's start, grown by the most any of its points
// can move during the step); an FCL dynamic AABB tree finds the overlapping
// pairs, and only those pairs are narrow-phase checked at the step's sub-steps.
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
  // it stays at the last one after that. Returns the earliest conflict; ties
  // go to the lowest (i, j).
  // When `num_conflicts` is given, the scan goes on to the end and counts
  // the agent pairs that collide at some sub-step.
  std::optional<TeamConflict> first_conflict(const std::vector<const std::vector<Config>*>& samples,
                                             long* num_conflicts = nullptr) const;

  // The same answer by checking every pair at every sub-step; for tests and benchmarks.
  std::optional<TeamConflict> first_conflict_brute_force(
      const std::vector<const std::vector<Config>*>& samples) const;

  long narrow_phase_calls() const { return narrow_calls_; }

 private:
  struct Broadphase;
  std::vector<std::shared_ptr<const MountedRobot>> robots_;
  int substeps_;
  std::unique_ptr<Broadphase> broadphase_;
  mutable long narrow_calls_ = 0;
};

}  // namespace mrmp
