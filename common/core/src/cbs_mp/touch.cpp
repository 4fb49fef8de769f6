// The third child's kTouch constraints: where on its roadmap, and until
// when, an agent can still be touching the other robot at the instant.
#include <queue>

#include "environment.h"

namespace mrmp::cbs_mp_detail {

bool RoadmapEnvironment::TouchWindows::reachable(int v, int step) const {
  for (size_t i = 0; i < latest.size(); ++i) {
    if (static_cast<long>(step) * kSubsteps <= touch_at[i] &&
        step > (*latest[i])[static_cast<size_t>(v)])
      return false;
  }
  return true;
}

bool RoadmapEnvironment::touch_windows(const TeamAgent& ta,
                                       const std::vector<const Constraint*>& cs, bool allow_wait,
                                       std::vector<Transform>* tf, TouchWindows* out) const {
  const Roadmap& rm = ta.prm->roadmap();
  for (const Constraint* c : cs) {
    if (c->kind != Constraint::Kind::kTouch) continue;
    if (!c->latest) {
      c->latest = std::make_shared<const std::vector<int>>(
          latest_departure(rm, touch_departures(ta, *c, allow_wait, tf)));
    }
    if (*std::max_element(c->latest->begin(), c->latest->end()) < 0) return false;
    out->latest.push_back(c->latest.get());
    out->touch_at.push_back(c->substep);
  }
  return true;
}

std::vector<int> RoadmapEnvironment::touch_departures(const TeamAgent& ta, const Constraint& c,
                                                      bool allow_wait,
                                                      std::vector<Transform>* tf) const {
  const Roadmap& rm = ta.prm->roadmap();
  const MountedRobot& robot = *ta.robot;
  const RobotModel& model = robot.model();
  const Aabb other = robot_aabb(*c.robot, c.q, tf);
  std::vector<int> best(static_cast<size_t>(rm.num_vertices()), -1);
  const long k = c.substep;
  // The roadmap is undirected: steps to the start are steps from it.
  const std::shared_ptr<const StepsToGoal> to_start = ta.prm->steps_to(ta.start);
  const std::vector<int>& from_start = to_start->steps;
  auto touches = [&](const Config& mine) { return robots_collide(robot, mine, *c.placed); };
  auto overlaps = [&](Aabb box, double grow) {
    box.min.array() -= grow;
    box.max.array() += grow;
    return (box.min.array() <= other.max.array()).all() &&
           (other.min.array() <= box.max.array()).all();
  };
  for (int u = 0; u < rm.num_vertices(); ++u) {
    const int earliest = from_start[static_cast<size_t>(u)];
    if (earliest < 0 || earliest > k / kSubsteps) continue;  // cannot be at u by k
    const Config& qu = rm.vertex(u);
    const Aabb box = robot_aabb(robot, qu, tf);
    // Resting at u through k (waiting, or the goal after arrival).
    if ((allow_wait || u == ta.goal) && overlaps(box, 0.0) && touches(qu)) {
      best[static_cast<size_t>(u)] = static_cast<int>(k / kSubsteps);
    }
    for (const RoadmapEdge& e : rm.edges(u)) {
      const Config& qv = rm.vertex(e.to);
      if (!overlaps(box, model.max_displacement(qu, qv))) continue;
      // Departures t0 with 10 t0 <= k <= 10 (t0 + steps), latest first.
      for (long t0 = k / kSubsteps; t0 >= earliest && (t0 + e.steps) * kSubsteps >= k; --t0) {
        if (t0 <= best[static_cast<size_t>(u)]) break;
        const double s =
            static_cast<double>(k - t0 * kSubsteps) / static_cast<double>(e.steps * kSubsteps);
        if (touches(model.interpolate(qu, qv, s))) {
          best[static_cast<size_t>(u)] = static_cast<int>(t0);
          break;
        }
      }
    }
  }
  return best;
}

std::vector<int> RoadmapEnvironment::latest_departure(const Roadmap& rm, std::vector<int> latest) {
  using Item = std::pair<int, int>;  // (latest, vertex), largest first
  std::priority_queue<Item> open;
  for (int v = 0; v < rm.num_vertices(); ++v) {
    if (latest[static_cast<size_t>(v)] >= 0) open.push({latest[static_cast<size_t>(v)], v});
  }
  while (!open.empty()) {
    const auto [l, v] = open.top();
    open.pop();
    if (l != latest[static_cast<size_t>(v)]) continue;
    for (const RoadmapEdge& e : rm.edges(v)) {
      const int cand = l - e.steps;
      if (cand > latest[static_cast<size_t>(e.to)]) {
        latest[static_cast<size_t>(e.to)] = cand;
        open.push({cand, e.to});
      }
    }
  }
  return latest;
}

}  // namespace mrmp::cbs_mp_detail
