// The in-memory form of a scenario: workspace and robot models (configuration),
// agents and planner options (per request). Parsing lives in mrmp_io.
#pragma once

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mrmp/core/geometry.h"
#include "mrmp/core/planner_options.h"
#include "mrmp/core/robot_model.h"

namespace mrmp {

struct Workspace {
  std::string name;
  Aabb bounds{Vec3::Zero(), Vec3::Zero()};
  std::vector<Shape> obstacles;
};

struct Agent {
  std::string id;
  std::string model;
  Pose base;  // mounting; identity for mobile robots
  Config start;
  Config goal;
};

// The team's cost (or bound) `team` with one more agent's `agent` added: their
// sum, or the largest. Start from 0.
template <class T>
T add_to_team_cost(Objective o, T team, T agent) {
  return o == Objective::kSumOfCosts ? team + agent : std::max(team, agent);
}

struct Scenario {
  std::string source;  // file name, for messages
  Workspace workspace;
  std::map<std::string, std::shared_ptr<const RobotModel>> robot_models;
  std::vector<Agent> agents;
  PlannerOptions planner;
};

}  // namespace mrmp
