// A team planning problem prepared for the planners: the collision world,
// each agent's mounted robot, checkers and roadmap. Agents of the same robot
// model and mounting share one roadmap.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mrmp/core/collision_world.h"
#include "mrmp/core/plan.h"
#include "mrmp/core/request_limits.h"
#include "mrmp/core/roadmap_set.h"
#include "mrmp/core/scenario.h"
#include "mrmp/core/team_agent.h"
#include "mrmp/core/termination.h"

namespace mrmp {

class Team {
 public:
  // Checks the request (limits, dimensions, finiteness, valid and separated
  // starts and goals) and builds nothing heavy; see prepare().
  // Cheap checks first (options, numbers and their ranges, models: see
  // input_checks.h), then the collision world, then the starts and goals.
  // With `stop`, the world's construction stops at the deadline (a
  // `timeout` or `cancelled` error). With `world`: *world, when set, is the
  // workspace's world and is used as it is; else the world built here is
  // left in it, for the Team (one build per request, not two).
  static std::optional<PlanError> check_request(
      const Scenario& scenario, const RequestLimits& limits = {}, const Termination* stop = nullptr,
      std::shared_ptr<const CollisionWorld>* world = nullptr);

  // With `roadmaps`, the team plans on (and grows) that set, which must be of
  // the scenario's workspace; without, on a private set built for this
  // request, on `world` when given (check_request's).
  explicit Team(const Scenario& scenario, RoadmapSet* roadmaps = nullptr,
                std::shared_ptr<const CollisionWorld> world = nullptr);

  // Builds the initial roadmaps and connects starts and goals; when a start and
  // goal lie in different components it grows that roadmap a few rounds, then
  // reports infeasible naming the agent.
  std::optional<PlanError> prepare(const Termination& stop, int connect_rounds = 3);

  // Grows the roadmap of agent i by the scenario's growth_samples. False
  // when it holds max_roadmap_vertices already and so did not grow.
  bool grow(size_t i, const Termination& stop);
  // Grows the roadmaps of these agents once each (agents sharing one grow it
  // once), up to planner.threads at a time: each roadmap's growth depends on
  // that roadmap alone, so the roadmaps are the one-thread ones. The set's
  // growth observer is called in the agents' order, on this thread.
  // Roadmaps at max_roadmap_vertices are left as they are; false when no
  // roadmap grew for that reason.
  bool grow_agents(const std::vector<size_t>& agents, const Termination& stop);
  // The roadmap size past which no roadmap of this team grows.
  void set_max_roadmap_vertices(long n) { max_roadmap_vertices_ = n; }
  // The error a planner reports when growth is needed and refused.
  PlanError resource_limit_error() const;

  const Scenario& scenario() const { return scenario_; }
  const PlannerOptions& options() const { return scenario_.planner; }
  std::vector<TeamAgent>& agents() { return agents_; }
  const std::vector<TeamAgent>& agents() const { return agents_; }
  std::map<std::string, long> roadmap_sizes() const;

 private:
  void report_progress(const Termination& stop) const;

  const Scenario& scenario_;
  std::unique_ptr<RoadmapSet> own_roadmaps_;
  RoadmapSet* roadmaps_;
  std::vector<TeamAgent> agents_;
  long max_roadmap_vertices_ = RequestLimits{}.max_roadmap_vertices;
};

}  // namespace mrmp
