// CBS-MP's environment for the generic high level (cbs.h): per-agent
// roadmaps, sub-step constraints, and the caches the low level keeps for one
// query. Private to cbs_mp/: its members are defined across the folder, one
// concept per file (low_level.cpp, touch.cpp, tie_breaking.cpp, splits.cpp,
// placements.cpp, environment.cpp).
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mrmp/core/cbs.h"
#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/conflict_detection.h"

namespace mrmp::cbs_mp_detail {

constexpr int kSubsteps = 10;
constexpr size_t kChunk = 8;  // steps per chunk box of a path (see PathData)

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Boxes are filters in front of the narrow phase: pairs less than this apart
// are always narrow-phase checked (well above FCL's tolerance).
constexpr double kBoxMargin = 1e-4;

inline bool overlap(const Aabb& a, const Aabb& b) {
  return (a.min.array() <= b.max.array() + kBoxMargin).all() &&
         (b.min.array() <= a.max.array() + kBoxMargin).all();
}

inline const Config& at(const std::vector<Config>& samples, long k) {
  return samples[std::min(static_cast<size_t>(k), samples.size() - 1)];
}

// The CBS environment on per-agent roadmaps (see cbs.h for the contract).
class RoadmapEnvironment {
 public:
  struct PathData {
    std::vector<TimedState> states;
    std::vector<Config> samples;   // at every sub-step up to the arrival
    std::vector<Aabb> step_boxes;  // the robot's bounds at every whole step, for tie-breaking
    Aabb bounds{Vec3::Zero(), Vec3::Zero()};  // the union of step_boxes
    // chunk_boxes[c]: the union of step_boxes[kChunk c .. kChunk (c + 1)], a
    // filter in front of them (the last one also holds the rest at the goal)
    std::vector<Aabb> chunk_boxes;
    // The robot placed at every whole step, when the focal low level counts
    // conflicts exactly (see exact_counts_); else empty.
    std::vector<PlacedRobot> step_placed;
    long lower_bound = 0;  // no path obeying the same constraints arrives earlier
  };
  // Immutable once planned and shared: a conflict-tree node copies its
  // parent's paths, and a path's samples (ten configurations a step) would
  // otherwise be copied into every node of the tree.
  struct Path {
    std::shared_ptr<const PathData> data;
    const PathData* operator->() const { return data.get(); }
    bool planned() const { return data != nullptr; }
  };
  // A constraint on one agent at one sub-step k. kAvoid is the paper's: do
  // not touch the other robot at configuration q. kTouch and kNotAt make the
  // third child that keeps the split complete (see constraints_from_conflict).
  struct Constraint {
    // kAvoidFrom and kArriveAfter are the two children of a target conflict
    // (see first_conflict): avoid the other robot at q at every sub-step from
    // `substep` on; arrive (come to rest at the goal) after `substep`.
    enum class Kind { kAvoid, kTouch, kNotAt, kAvoidFrom, kArriveAfter };
    Kind kind = Kind::kAvoid;
    long substep = 0;
    Config q;  // the other robot's (kAvoid, kTouch) or this agent's own (kNotAt)
    const MountedRobot* robot = nullptr;        // the other robot (kAvoid, kTouch)
    Aabb box{Vec3::Zero(), Vec3::Zero()};       // the other robot's bounds at q (kAvoid, kTouch)
    std::shared_ptr<const PlacedRobot> placed;  // the other robot at q (kAvoid, kTouch)
    // kTouch: per vertex, the last step to leave it and still touch in time
    // (computed on first use, shared by the copies in descendant nodes).
    mutable std::shared_ptr<const std::vector<int>> latest;
    // kAvoid, kTouch: whether the agent's motions (u, v, departure) break it,
    // as found so far. The low level meets the same motions against the same
    // constraint in every descendant node, so the copies share what one found
    // (a cache of a fixed function: no answer changes, as a constraint lives
    // in one query's tree and the roadmaps, so the vertex ids in the keys,
    // stay fixed for the query; growth starts a new one). At most kVerdicts
    // per constraint and kVerdictBudget in all, so that the cache stays small
    // next to the tree's own memory budget.
    mutable std::shared_ptr<std::unordered_map<uint64_t, bool>> verdicts;
  };
  static constexpr size_t kVerdicts = 1 << 12;
  static constexpr size_t kVerdictBudget = size_t{1} << 21;  // about 100 MB
  struct Conflict {
    TeamConflict at;
    Config qi, qj;    // both agents at the conflict's sub-step
    long window = 0;  // first sub-step of the time step holding it
    // The two-way split's constraints: both agents at sub-steps wk (see first_conflict).
    std::vector<Config> wi, wj;
    std::vector<long> wk;
    // A target conflict: one agent (at.i if rester_is_i, else at.j) rests at
    // its goal from before the conflict on, and the other one runs into it.
    bool target = false;
    bool rester_is_i = false;
  };

  // `complete`: split conflicts three ways, so that no plan is lost (see
  // constraints_from_conflict); otherwise the paper's two children only.
  // `suboptimality` w > 1: the low level is a focal search (ECBS), returning
  // a path at most w times the cheapest, with fewer conflicts.
  RoadmapEnvironment(Team& team, const Termination& stop, CbsMpStats& stats, bool complete,
                     double suboptimality, int interval_steps, bool finish_discarded = false)
      : team_(team),
        stop_(stop),
        stats_(stats),
        complete_(complete),
        suboptimality_(suboptimality),
        interval_steps_(interval_steps),
        target_split_(!complete && interval_steps > 0),
        exact_counts_(suboptimality > 1.0 && any_loose_box(team)),
        detector_(robots(team)),
        boxes_(team.agents().size()),
        placed_(team.agents().size()),
        motion_placed_(team.agents().size()),
        removed_(team.agents().size()),
        finish_discarded_(finish_discarded) {}

  size_t num_agents() const { return team_.agents().size(); }
  bool stop() const { return stop_.stop(); }
  long path_cost(const Path& p) const { return p->states.back().step; }
  long path_lower_bound(const Path& p) const { return p->lower_bound; }
  size_t path_bytes(const Path& p) const;

  // On a lazy roadmap, the walk found has its unchecked edges checked, and
  // the search runs again without those that fail (each failure removes an
  // edge, so this ends). The walk kept is the best on a roadmap that holds
  // every valid edge, so it is the best on the checked one too.
  //
  // Two calls may run at once for agents on different roadmaps (see
  // concurrent_low_level): a call touches its agent's roadmap and caches, the
  // shared budgets are atomic, and its counts are added under a lock.
  bool low_level(size_t agent, const std::vector<Constraint>& constraints,
                 const std::vector<Path>& current, Path* path);

  // See Cbs: agents with roadmaps of their own, when the request allows threads.
  bool concurrent_low_level(size_t a, size_t b) const {
    const auto& agents = team_.agents();
    return team_.options().threads > 1 && a != b && agents[a].prm != agents[b].prm;
  }
  void abandon_low_level(bool abandon) {
    abandon_.store(abandon && !finish_discarded_, std::memory_order_relaxed);
  }
  // The edges the call removed go back, so that later searches see the
  // roadmap they would have seen without it: the plan is the one-thread
  // plan on lazy roadmaps too. (Its checks that passed stay marked, which
  // saves work and changes no search.)
  void discard_low_level(size_t agent);

  // One space-time search of the low level (low_level.cpp), on the roadmap
  // as it is; its counts go to `ls`.
  bool low_level_once(size_t agent, const std::vector<Constraint>& constraints_in,
                      const std::vector<Path>& current, Path* path, CbsMpStats& ls);

  // The earliest conflict. For the two-way split, also both agents'
  // configurations at every sub-step of the time step holding it or, in
  // focal mode, at the whole steps from it on while the two keep colliding
  // (up to planner.experimental.split_interval more) and at the conflict's sub-step: robots that
  // cross collide for several steps, and a constraint on one step only moves
  // the collision to the next, one tree level per step. Each child still
  // excludes the conflict found, so the search progresses, and focal mode's
  // bound is the agents' shortest arrivals alone, which no split affects. The
  // interval split is not complete (it drops plans where both robots deviate a little
  // within the interval), as the one-step split is not either: a tree that
  // runs out grows the roadmaps, and on fixed roadmaps the complete split
  // searches them (query_cbs_mp), so no request is wrongly found infeasible.
  std::optional<Conflict> first_conflict(const std::vector<Path>& paths, long* num_conflicts);

  std::pair<size_t, size_t> conflict_agents(const Conflict& c) const { return {c.at.i, c.at.j}; }

  // The same conflict with the interval split's interval halved (in whole
  // steps), then the conflict's own sub-step alone (the paper's constraint);
  // none past that, or for the complete split and the one-step split. Every
  // weaker split still holds the conflict's sub-step, so each child still
  // excludes the conflict found. An interval can leave an agent that may not
  // wait no first move at all (interlocked arms: a neighbour sweeping in over
  // several steps can leave both children without a path), and growing the
  // roadmaps does not revive a dead split; a weaker one can.
  std::optional<Conflict> weaker_conflict(const Conflict& c) const;

  // Agents i and j collide at sub-step k, at configurations p_i and p_j.
  // Complete split (the certificate phase). The paper's two children: i avoids p_j at k; j avoids
  // p_i at k. They miss the plans where, at k, i touches p_j and j touches p_i while the two are
  // apart, so a third child, planned only when the search reaches it, holds
  // exactly those: i touches p_j, j touches p_i, neither at its own p. Every
  // conflict-free plan lies in one of the three, so no optimum is lost.
  std::vector<CbsChild<Constraint>> constraints_from_conflict(const Conflict& c) const;

 private:
  class MotionCheck;      // the low level's motion test (low_level.cpp)
  class ConflictCounter;  // the low level's tie-breaking (tie_breaking.h)
  // The kTouch constraints of one low-level call (touch.cpp).
  struct TouchWindows {
    std::vector<const std::vector<int>*> latest;  // per kTouch constraint
    std::vector<long> touch_at;
    bool empty() const { return latest.empty(); }
    // Whether the agent at vertex v at `step` can still touch in time.
    bool reachable(int v, int step) const;
  };

  // A kTouch constraint pins the agent near another robot at one instant.
  // Find the roadmap traversals that are there then; false means no path.
  bool touch_windows(const TeamAgent& ta, const std::vector<const Constraint*>& cs, bool allow_wait,
                     std::vector<Transform>* tf, TouchWindows* out) const;

  // The path data of a walk the low level found.
  std::shared_ptr<PathData> path_data(const TeamAgent& ta, const SpaceTimeResult& r,
                                      std::vector<Transform>* tf) const;

  // The agent's bounds at every vertex of its roadmap, which stays fixed for
  // the whole query.
  const std::vector<Aabb>& vertex_boxes(size_t agent);

  // The agent placed at every vertex of its roadmap, on demand.
  const PlacedRobot& vertex_placed(size_t agent, int u);

  // The agent placed at whole step k (1..steps) of its motion u -> v, on
  // demand and kept for the query (its roadmaps stay fixed until the query
  // ends, and growth starts a new one): the focal count meets the same motions at
  // many departure times and in many low-level calls, and an arm's forward
  // kinematics is not cheap. Past kPlacedBudget placements
  // in all, they are computed each time instead.
  const PlacedRobot& motion_placed(size_t agent, int u, int v, int k, int steps);

  // For a kTouch constraint at sub-step k: per vertex u, the latest step at
  // which the agent may leave u (along an edge, or by waiting or resting there)
  // and be touching the other robot at k; -1 where none.
  //
  // Only departures the agent can make count: it cannot be at u before
  // from_start[u], the fewest steps from its start to u, so departures at
  // t0 < from_start[u] are not tried (nor any u with from_start[u] > k / 10).
  // No answer of the low level changes: a state (v, t) it reaches has
  // t >= from_start[v], so a departure at u that a walk from (v, t) makes is
  // at t + steps(v, u) >= from_start[v] + steps(v, u) >= from_start[u], and
  // latest_departure keeps, at every reachable state, the departures that
  // count. Conflicts come early in a plan, so most of a large roadmap is
  // skipped.
  std::vector<int> touch_departures(const TeamAgent& ta, const Constraint& c, bool allow_wait,
                                    std::vector<Transform>* tf) const;

  // latest[v] = max over u of (departure[u] - steps from v to u): the last
  // step at which leaving v can still make one of those departures.
  static std::vector<int> latest_departure(const Roadmap& rm, std::vector<int> latest);

  static std::vector<std::shared_ptr<const MountedRobot>> robots(const Team& team);

  static bool any_loose_box(const Team& team);

  Team& team_;
  const Termination& stop_;
  CbsMpStats& stats_;
  bool complete_;
  double suboptimality_;
  int interval_steps_;
  bool target_split_;  // split target conflicts their own way (see first_conflict)
  // The focal low level counts a conflict where the robots' boxes overlap at
  // a whole step: exact for robots that only translate (holonomic_2d), far
  // too coarse for an arm, whose box spans its reach. With any other robot in
  // the team, overlapping boxes are narrow-phase checked.
  bool exact_counts_;
  std::atomic<size_t> verdict_entries_{0};  // in every constraint's verdicts (see Constraint)
  std::atomic<bool> abandon_{false};        // see abandon_low_level
  std::mutex stats_mutex_;                  // see low_level
  ConflictDetector detector_;
  std::vector<std::vector<Aabb>> boxes_;
  std::vector<std::vector<std::optional<PlacedRobot>>> placed_;  // see vertex_placed
  // See motion_placed. A placement of a two-link arm is about 0.5 kB.
  static constexpr size_t kPlacedBudget = size_t{1} << 18;
  std::vector<std::unordered_map<uint64_t, PlacedRobot>> motion_placed_;
  std::atomic<size_t> placed_entries_{0};
  // Per agent, the edges its latest low-level call removed (see discard_low_level).
  std::vector<std::vector<RemovedEdge>> removed_;
  bool finish_discarded_;  // CbsMpQueryOptions::finish_discarded_children
};

}  // namespace mrmp::cbs_mp_detail
