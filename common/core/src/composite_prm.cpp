#include "mrmp/core/composite_prm.h"

#include <algorithm>
#include <chrono>
#include <queue>

#include "mrmp/core/roadmap.h"
#include "mrmp/core/team.h"

namespace mrmp {

namespace {

constexpr int kSubsteps = 10;
using JointConfig = std::vector<Config>;

// The joint roadmap: a Roadmap over flattened joint configurations (for its
// graph, lazy-edge bookkeeping and nearest neighbours), with each vertex's
// per-agent configurations kept for the checks.
class JointRoadmap {
 public:
  JointRoadmap(Team& team) : team_(team), graph_(joint_dimensions(team)) {}

  int num_vertices() const { return graph_.num_vertices(); }
  const JointConfig& vertex(int v) const { return vertices_[static_cast<size_t>(v)]; }
  const std::vector<RoadmapEdge>& edges(int v) const { return graph_.edges(v); }

  bool valid(const JointConfig& q) const {
    const auto& agents = team_.agents();
    for (size_t i = 0; i < agents.size(); ++i) {
      if (!agents[i].prm->motion().checker().is_valid(q[i])) return false;
    }
    for (size_t i = 0; i < agents.size(); ++i) {
      for (size_t j = i + 1; j < agents.size(); ++j) {
        if (robots_collide(*agents[i].robot, q[i], *agents[j].robot, q[j])) return false;
      }
    }
    return true;
  }

  int steps(const JointConfig& a, const JointConfig& b) const {
    int s = 1;
    for (size_t i = 0; i < a.size(); ++i)
      s = std::max(s, team_.agents()[i].prm->steps_for(a[i], b[i]));
    return s;
  }

  bool motion_valid(const JointConfig& a, const JointConfig& b, int steps) const {
    const auto& agents = team_.agents();
    for (size_t i = 0; i < agents.size(); ++i) {
      if (!agents[i].prm->motion().check_motion(a[i], b[i], steps)) return false;
    }
    const long n = static_cast<long>(steps) * kSubsteps;
    JointConfig q(a.size());
    for (long k = 1; k < n; ++k) {
      const double s = static_cast<double>(k) / static_cast<double>(n);
      for (size_t i = 0; i < agents.size(); ++i)
        q[i] = agents[i].robot->model().interpolate(a[i], b[i], s);
      for (size_t i = 0; i < agents.size(); ++i) {
        for (size_t j = i + 1; j < agents.size(); ++j) {
          if (robots_collide(*agents[i].robot, q[i], *agents[j].robot, q[j])) return false;
        }
      }
    }
    return true;
  }

  // With `lazy`, the joint edges are added unchecked (Lazy PRM, as the agents'
  // roadmaps with planner.lazy_edges): check_path checks those a path uses.
  int add(const JointConfig& q, int neighbors, bool lazy) {
    vertices_.push_back(q);
    const Config flat = flatten(q);
    const int v = graph_.add_vertex(flat);
    for (int u : graph_.nearest(flat, neighbors + 1)) {
      if (u == v) continue;
      const int s = steps(vertex(u), q);
      if (lazy || motion_valid(vertex(u), q, s)) graph_.add_edge(u, v, s, 0.0, !lazy);
    }
    return v;
  }

  // Checks the unchecked edges of `path`: marks those that pass, removes
  // those that fail (as Prm::check_walk). True if every edge of the path is
  // valid.
  bool check_path(const std::vector<std::pair<int, int>>& path) {
    bool valid = true;
    for (size_t i = 1; i < path.size(); ++i) {
      const int a = path[i - 1].first, b = path[i].first;
      const RoadmapEdge* ab = graph_.edge(a, b);
      if (!ab || ab->checked) continue;
      if (motion_valid(vertex(a), vertex(b), ab->steps)) {
        graph_.mark_checked(a, b);
      } else {
        graph_.remove_edge(a, b);
        valid = false;
      }
    }
    return valid;
  }

  JointConfig sample(uint64_t seed, uint64_t index) const {
    JointConfig q;
    for (size_t i = 0; i < team_.agents().size(); ++i) {
      const ValidityChecker& c = team_.agents()[i].prm->motion().checker();
      q.push_back(uniform_sample(seed + 7919 * i, index, c.lower(), c.upper()));
    }
    return q;
  }

  // Fewest steps from `from` to `to`, as vertex sequence with arrival steps.
  std::vector<std::pair<int, int>> shortest(int from, int to, const Termination& stop) const {
    const size_t n = vertices_.size();
    std::vector<int> dist(n, -1), parent(n, -1);
    using Item = std::pair<int, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    dist[static_cast<size_t>(from)] = 0;
    open.push({0, from});
    while (!open.empty() && !stop.stop()) {
      const auto [d, v] = open.top();
      open.pop();
      if (d != dist[static_cast<size_t>(v)]) continue;
      if (v == to) break;
      for (const RoadmapEdge& e : edges(v)) {
        int& du = dist[static_cast<size_t>(e.to)];
        if (du < 0 || d + e.steps < du) {
          du = d + e.steps;
          parent[static_cast<size_t>(e.to)] = v;
          open.push({du, e.to});
        }
      }
    }
    std::vector<std::pair<int, int>> path;
    if (dist[static_cast<size_t>(to)] < 0) return path;
    for (int v = to; v >= 0; v = parent[static_cast<size_t>(v)])
      path.push_back({v, dist[static_cast<size_t>(v)]});
    std::reverse(path.begin(), path.end());
    return path;
  }

 private:
  static std::vector<NearestNeighbors::Dimension> joint_dimensions(const Team& team) {
    std::vector<NearestNeighbors::Dimension> dims;
    for (const TeamAgent& a : team.agents()) {
      for (const auto& d : NearestNeighbors::dimensions_of(a.robot->model())) dims.push_back(d);
    }
    return dims;
  }
  static Config flatten(const JointConfig& q) {
    Eigen::Index n = 0;
    for (const Config& c : q) n += c.size();
    Config f(n);
    int o = 0;
    for (size_t i = 0; i < q.size(); ++i) {
      f.segment(o, q[i].size()) = q[i];
      o += static_cast<int>(q[i].size());
    }
    return f;
  }

  Team& team_;
  Roadmap graph_;
  std::vector<JointConfig> vertices_;
};

}  // namespace

Plan plan_composite_prm(const Scenario& scenario, const std::atomic<bool>* cancel) {
  PlanContext context;
  context.cancel = cancel;
  return plan_composite_prm(scenario, context);
}

// Stays long: one linear pass (checks, roadmap, search, plan) whose steps share the plan's state.
Plan plan_composite_prm(const Scenario& scenario, const PlanContext& context) {
  const auto t0 = std::chrono::steady_clock::now();
  const PlannerOptions& o = scenario.planner;
  Plan plan;
  plan.algorithm = Algorithm::kCompositePrm;
  plan.objective = o.objective;
  plan.time_step = o.time_step;
  auto finish = [&](Plan& p) {
    p.stats.planning_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return p;
  };
  // The deadline runs from here: the checks and the collision world count.
  Termination stop(o.time_limit, context.cancel, context.progress, context.work_budget);
  std::shared_ptr<const CollisionWorld> world =
      context.roadmaps ? context.roadmaps->world() : nullptr;
  if (auto err = Team::check_request(scenario, context.limits, &stop, &world)) {
    plan.status = status_for_error(err->code);
    plan.error = *err;
    return finish(plan);
  }
  Team team(scenario, context.roadmaps, world);
  team.set_max_roadmap_vertices(context.limits.max_roadmap_vertices);
  JointRoadmap jr(team);
  JointConfig start, goal;
  for (const TeamAgent& a : team.agents()) {
    start.push_back(a.robot->model().normalize(a.agent->start));
    goal.push_back(a.robot->model().normalize(a.agent->goal));
  }
  const bool lazy = o.lazy_edges;
  const int s = jr.add(start, o.neighbors, lazy);
  const int g = jr.add(goal, o.neighbors, lazy);
  uint64_t drawn = 0;
  int budget = o.roadmap_samples;
  // The shortest path whose edges all pass their checks (lazy: found again
  // without each edge that fails).
  auto checked_shortest = [&] {
    std::vector<std::pair<int, int>> p = jr.shortest(s, g, stop);
    while (!p.empty() && !jr.check_path(p)) p = jr.shortest(s, g, stop);
    return p;
  };
  std::vector<std::pair<int, int>> path = checked_shortest();
  while (path.empty()) {
    if (stop.stop()) {
      plan.status = stop.stop_status();
      plan.error = PlanError{to_string(plan.status),
                             "no joint path within the time limit after " +
                                 std::to_string(jr.num_vertices()) + " joint vertices",
                             ""};
      plan.stats.roadmap_vertices["joint"] = jr.num_vertices();
      return finish(plan);
    }
    // The joint roadmap is this request's alone, but bounded all the same.
    if (jr.num_vertices() >= context.limits.max_roadmap_vertices) {
      plan.status = Status::kTimeout;
      plan.error = team.resource_limit_error();
      plan.stats.roadmap_vertices["joint"] = jr.num_vertices();
      return finish(plan);
    }
    for (int i = 0; i < budget && !stop.stop(); ++i) {
      const JointConfig q = jr.sample(o.seed, drawn++);
      if (jr.valid(q)) jr.add(q, o.neighbors, lazy);
    }
    budget = o.growth_samples;
    ++plan.stats.roadmap_growths;
    path = checked_shortest();
  }
  plan.status = Status::kSolved;
  for (size_t i = 0; i < team.agents().size(); ++i) {
    AgentPath ap;
    ap.id = team.agents()[i].agent->id;
    for (const auto& [v, step] : path)
      ap.waypoints.push_back({step * o.time_step, jr.vertex(v)[i]});
    // The agent arrives when it reaches its goal for good; drop the rest.
    while (ap.waypoints.size() >= 2 &&
           ap.waypoints[ap.waypoints.size() - 2].q == ap.waypoints.back().q) {
      ap.waypoints.pop_back();
    }
    plan.agents.push_back(std::move(ap));
  }
  for (const AgentPath& ap : plan.agents) {
    plan.cost = add_to_team_cost(o.objective, plan.cost, ap.arrival_time());
  }
  // Each agent's shortest time on its own bounds any team plan from below.
  for (const TeamAgent& a : team.agents()) {
    const double t = a.robot->model().motion_time(a.agent->start, a.agent->goal);
    const double lb = std::ceil(t / o.time_step - 1e-9) * o.time_step;
    plan.lower_bound = add_to_team_cost(o.objective, plan.lower_bound, lb);
  }
  plan.stats.roadmap_vertices["joint"] = jr.num_vertices();
  return finish(plan);
}

}  // namespace mrmp
