// The low-level search: A* over (roadmap vertex, arrival step).
//
// Optimality is over the set of timed roadmap walks that start at the start
// vertex at step 0, traverse roadmap edges (each taking its whole number of
// steps) and, when allowed, wait one step in place; vertices may be revisited.
// A walk ends at the goal at an arrival step from which the agent can stay at
// the goal forever. Among those walks it returns one with the earliest arrival.
//
// With `suboptimality` w > 1 it is a focal search (as ECBS's low level): it
// expands, among the open states whose f is at most w times the smallest open
// f, the one with the fewest conflicts. The walk it returns then arrives no
// later than w times the earliest arrival, and `lower_bound` (the smallest
// open f when it ended) is at most the earliest arrival.
#pragma once

#include <functional>
#include <vector>

#include "mrmp/core/roadmap.h"

namespace mrmp {

struct TimedState {
  int vertex = -1;
  int step = 0;
  bool operator==(const TimedState& o) const { return vertex == o.vertex && step == o.step; }
};

struct SpaceTimeQuery {
  const Roadmap* roadmap = nullptr;
  int start = -1;
  int goal = -1;
  // Steps to the goal per vertex (reverse Dijkstra), -1 where unreachable: the admissible
  // heuristic.
  const std::vector<int>* heuristic = nullptr;
  // Horizon: no walk arriving later is returned, and no state from which the
  // heuristic says the goal cannot be reached by then is pushed.
  int max_step = 1000;
  bool allow_wait = false;  // wait actions of one step
  int goal_hold_from = 0;   // earliest arrival step after which staying at the goal is safe
  // Motion u -> v departing at step t0 and taking `steps` (u == v: a wait of one step).
  std::function<bool(int u, int v, int t0, int steps)> motion_ok;
  // Optional: how many conflicts with other agents' current paths the motion
  // has. Among walks of equal length the search prefers fewer; it never
  // trades length for it.
  std::function<int(int u, int v, int t0, int steps)> conflicts;
  // Optional: false for states (vertex, step) known to lead nowhere.
  std::function<bool(int vertex, int step)> state_ok;
  StopFn stop;
  long max_expansions = 2'000'000;
  double suboptimality = 1.0;  // w >= 1: see above
};

struct SpaceTimeResult {
  bool found = false;
  bool stopped = false;  // stop() fired or the expansion cap was hit
  std::vector<TimedState> path;
  long expansions = 0;
  int conflicts = 0;
  int lower_bound = 0;  // no walk arrives earlier (the arrival itself when w = 1)
};

SpaceTimeResult space_time_astar(const SpaceTimeQuery& query);

// Fewest steps from every vertex to `goal` (-1 where unreachable).
std::vector<int> steps_to_goal(const Roadmap& roadmap, int goal);

}  // namespace mrmp
