#include "mrmp/core/plan_avoiding.h"

#include <unordered_map>

#include "mrmp/core/timed_path.h"

namespace mrmp {

namespace {

// With `whole_steps`, the moving robots are checked at whole steps only.
// Stays long: the placement pools and the motion test are one search's state, kept together.
SpaceTimeResult plan_avoiding_once(const TeamAgent& agent, const TimedObstacles& moving,
                                   bool allow_wait, int goal_hold_from, int max_step,
                                   const StopFn& stop, bool whole_steps = false) {
  const Prm& prm = *agent.prm;
  const Roadmap& rm = prm.roadmap();
  const MountedRobot& robot = *agent.robot;
  const int sub = moving.substeps();
  const std::shared_ptr<const StepsToGoal> h = prm.steps_to(agent.goal);
  SpaceTimeQuery q;
  q.roadmap = &rm;
  q.start = agent.start;
  q.goal = agent.goal;
  q.heuristic = &h->steps;
  q.allow_wait = allow_wait;
  q.goal_hold_from = goal_hold_from;
  q.max_step = max_step;
  q.stop = stop;
  // The robot placed at the sub-steps of a motion, each once per search and
  // when first checked: the search meets a motion at many departure times,
  // and placing the robot (forward kinematics and bounds) is costly on arms.
  // Past kPlacements in all, motions are placed
  // each time instead.
  constexpr size_t kPlacements = size_t{1} << 18;
  const size_t shapes = robot.model().shapes().size();
  // Kept per thread (up to kRetained placements) for the next search: memory
  // fresh from the system is faulted in page by page, at a cost that shows
  // on arms.
  constexpr size_t kRetained = size_t{1} << 14;
  thread_local std::vector<Transform> pool;  // shapes per placement
  thread_local std::vector<Aabb> pool_boxes;
  pool.clear();
  pool_boxes.clear();
  std::unordered_map<uint64_t, std::vector<int>> placed;  // per sub-step: index in the pools, or -1
  PlacedRobot me{&robot, {}};
  q.motion_ok = [&](int u, int v, int t0, int steps) {
    const Config& a = rm.vertex(u);
    const Config& b = rm.vertex(v);
    const long n = static_cast<long>(steps) * sub;
    const long k0 = static_cast<long>(t0) * sub;
    auto config_at = [&](long k) {
      return prm.model().interpolate(a, b, static_cast<double>(k) / static_cast<double>(n));
    };
    std::vector<int>* slots = nullptr;
    if (u < (1 << 24) && v < (1 << 24) && steps < (1 << 16)) {
      const uint64_t key = (static_cast<uint64_t>(u) << 40) | (static_cast<uint64_t>(v) << 16) |
                           static_cast<uint64_t>(steps);
      auto it = placed.find(key);
      if (it == placed.end() && pool_boxes.size() < kPlacements) {
        it = placed.emplace(key, std::vector<int>(static_cast<size_t>(n) + 1, -1)).first;
      }
      if (it != placed.end()) slots = &it->second;
    }
    auto touches = [&](long k) {
      int slot = slots ? (*slots)[static_cast<size_t>(k)] : -1;
      if (slot < 0 && (!slots || pool_boxes.size() >= kPlacements)) {
        return moving.collides(robot, config_at(k), k0 + k);
      }
      if (slot < 0) {
        slot = static_cast<int>(pool_boxes.size());
        pool_boxes.push_back(robot_aabb(robot, config_at(k), &me.transforms));
        pool.insert(pool.end(), me.transforms.begin(), me.transforms.end());
        (*slots)[static_cast<size_t>(k)] = slot;
      } else {
        const auto first = pool.begin() + static_cast<long>(static_cast<size_t>(slot) * shapes);
        me.transforms.assign(first, first + static_cast<long>(shapes));
      }
      return moving.collides(me, pool_boxes[static_cast<size_t>(slot)], k0 + k);
    };
    // Whole steps first, then the sub-steps between: the same verdict, and
    // most motions that fail do so for several sub-steps in a row (arms
    // passing one another), so they fail sooner than when checked in order.
    for (long k = 0; k <= n; k += sub) {
      if (touches(k)) return false;
    }
    if (whole_steps) return true;
    for (long k = 1; k < n; ++k) {
      if (k % sub != 0 && touches(k)) return false;
    }
    return true;
  };
  SpaceTimeResult r = space_time_astar(q);
  if (pool_boxes.capacity() > kRetained) {
    std::vector<Transform>().swap(pool);
    std::vector<Aabb>().swap(pool_boxes);
  }
  return r;
}

}  // namespace

SpaceTimeResult plan_avoiding(const TeamAgent& agent, const TimedObstacles& moving, bool allow_wait,
                              int goal_hold_from, int max_step, const StopFn& stop) {
  // On a lazy roadmap, until the walk found is made of checked edges: each
  // failed check removes an edge, so this ends.
  long expansions = 0;
  for (;;) {
    SpaceTimeResult r =
        plan_avoiding_once(agent, moving, allow_wait, goal_hold_from, max_step, stop);
    expansions += r.expansions;
    if (!r.found || agent.prm->check_walk(walk_of(r.path))) {
      r.expansions = expansions;
      return r;
    }
  }
}

bool may_avoid(const TeamAgent& agent, const TimedObstacles& moving, bool allow_wait,
               int goal_hold_from, int max_step, const StopFn& stop) {
  const SpaceTimeResult r =
      plan_avoiding_once(agent, moving, allow_wait, goal_hold_from, max_step, stop, true);
  return r.found || r.stopped;
}

}  // namespace mrmp
