#include "mrmp/bench/paper_scenarios.h"

#include <cmath>
#include <memory>
#include <stdexcept>

namespace mrmp::paper {

namespace {

Joint revolute(std::string name, const Vec3& origin, const Vec3& axis, double lower, double upper,
               double velocity, std::vector<Shape> link) {
  Joint j;
  j.name = std::move(name);
  j.origin.xyz = origin;
  j.axis = axis;
  j.lower = lower;
  j.upper = upper;
  j.max_velocity = velocity;
  j.link = std::move(link);
  return j;
}

// The paper's settings (Validation section): no waits, sum of costs.
PlannerOptions paper_options(int conflict_tree_limit) {
  PlannerOptions o;
  o.algorithm = Algorithm::kCbsMp;
  o.objective = Objective::kSumOfCosts;
  o.allow_wait = false;
  o.conflict_tree_limit = conflict_tree_limit;
  o.time_step = 0.1;
  return o;
}

Agent agent(std::string id, std::string model, Config start, Config goal, Pose base = {}) {
  Agent a;
  a.id = std::move(id);
  a.model = std::move(model);
  a.base = base;
  a.start = std::move(start);
  a.goal = std::move(goal);
  return a;
}

}  // namespace

const char* to_string(CrossingLayout layout) {
  return layout == CrossingLayout::kConstantDensity ? "constant-density" : "constant-spacing";
}

double crossing_side(int robots, CrossingLayout layout) {
  if (layout == CrossingLayout::kConstantSpacing) return robots + 2.0;
  return std::sqrt(static_cast<double>(robots) / kCrossingDensity);
}

Scenario crossing(int robots, CrossingLayout layout) {
  if (robots < 2 || robots % 2 != 0) {
    throw std::invalid_argument(
        "[mrmp::paper::crossing] Scenario I needs an even team of at "
        "least 2 robots, got " +
        std::to_string(robots));
  }
  const int lanes = robots / 2;
  const double side = crossing_side(robots, layout);
  // Lanes from 1.5 m to side - 2.5 m, as in crossing-8.yaml (1.5 .. 7.5 of 10).
  const double first = 1.5;
  const double spacing = lanes > 1 ? (side - 2.5 - first) / (lanes - 1) : 0.0;
  Scenario sc;
  sc.source = "paper scenario I (" + std::to_string(robots) + " robots, " + to_string(layout) + ")";
  sc.workspace.name = "crossing-" + std::to_string(robots);
  sc.workspace.bounds = Aabb{Vec3(0, 0, 0), Vec3(side, side, 1)};
  sc.robot_models["box"] = std::make_shared<RobotModel>(
      "box", RobotKind::kHolonomic2d, std::vector<Shape>{make_box(0.5, 0.5, 0.5, Vec3(0, 0, 0.25))},
      std::vector<Joint>{}, Eigen::Vector2d(1.0, 1.0));
  for (int k = 0; k < lanes; ++k) {
    const double lane = first + k * spacing;
    sc.agents.push_back(agent("lr-" + std::to_string(k), "box", make_config({0.5, lane}),
                              make_config({side - 0.5, lane})));
  }
  for (int k = 0; k < lanes; ++k) {
    const double lane = first + k * spacing;
    sc.agents.push_back(agent("bt-" + std::to_string(k), "box", make_config({lane, 0.5}),
                              make_config({lane, side - 0.5})));
  }
  sc.planner = paper_options(64);
  return sc;
}

ArmPinwheel arm_pinwheel(int arms) {
  // Found offline by a grid search (0.01 rad) over planar rectangles: for each
  // N, the start whose forearm tips come closest to the centre while every arm
  // keeps 5 to 10 cm from every other one. The goal is the mirror image.
  static const ArmPinwheel table[] = {
      {-0.46, 1.01}, {-0.48, 1.01}, {-0.47, 0.95}, {-0.51, 1.00},
      {-0.56, 1.09}, {-0.59, 1.12}, {-0.63, 1.18},
  };
  if (arms < 2 || arms > 8) {
    throw std::invalid_argument("[mrmp::paper::arms] Scenario II has 2 to 8 arms, got " +
                                std::to_string(arms));
  }
  return table[arms - 2];
}

Scenario arms(int n) {
  const ArmPinwheel pin = arm_pinwheel(n);
  const double radius = kArmRingRadius;
  // As four-arms.yaml: the square leaves 1.4 m beyond each base, so an arm
  // stretched straight outwards leaves the bounds (it has no reason to).
  const double side = 2.0 * (radius + 1.4);
  const Vec3 centre(side / 2, side / 2, 0);
  Scenario sc;
  sc.source = "paper scenario II (" + std::to_string(n) + " arms)";
  sc.workspace.name = "arm-cell-" + std::to_string(n);
  sc.workspace.bounds = Aabb{Vec3(0, 0, 0), Vec3(side, side, 1.5)};
  // examples/urdf/planar_arm.urdf, inline: pedestal, shoulder at 0.5 m,
  // upper arm 1 m, elbow, forearm 0.8 m, both about z.
  std::vector<Joint> joints;
  joints.push_back(revolute("shoulder", Vec3(0, 0, 0.5), Vec3::UnitZ(), -3.1, 3.1, 1.0,
                            {make_box(1.0, 0.15, 0.15, Vec3(0.5, 0, 0))}));
  joints.push_back(revolute("elbow", Vec3(1.0, 0, 0), Vec3::UnitZ(), -2.5, 2.5, 1.5,
                            {make_box(0.8, 0.12, 0.12, Vec3(0.4, 0, 0))}));
  sc.robot_models["arm"] = std::make_shared<RobotModel>(
      "arm", RobotKind::kSerialChain, std::vector<Shape>{make_cylinder(0.15, 0.4, Vec3(0, 0, 0.2))},
      std::move(joints), Eigen::Vector2d(1.0, 1.5));
  for (int i = 0; i < n; ++i) {
    // Arm 0 to the west of the centre (as four-arms.yaml's first arm), then
    // counter-clockwise; each base faces the centre.
    const double around = M_PI + 2.0 * M_PI * i / n;
    Pose base;
    base.xyz = centre + radius * Vec3(std::cos(around), std::sin(around), 0);
    base.rpy = Vec3(0, 0, wrap_angle(around + M_PI));
    sc.agents.push_back(agent("arm-" + std::to_string(i), "arm",
                              make_config({pin.shoulder, pin.elbow}),
                              make_config({-pin.shoulder, -pin.elbow}), base));
  }
  sc.planner = paper_options(16);
  return sc;
}

Scenario heterogeneous() {
  Scenario sc;
  sc.source = "paper scenario III (crane, ground robot, aerial robot)";
  sc.workspace.name = "construction-site";
  sc.workspace.bounds = Aabb{Vec3(0, 0, 0), Vec3(10, 8, 4)};
  sc.workspace.obstacles = {
      make_box(0.6, 0.6, 1.2, Vec3(5, 4, 0.6)),  // the crane's pedestal
      make_box(1.0, 1.0, 2.0, Vec3(2, 5.5, 1.0), Vec3(0, 0, 0.5)),
      make_sphere(0.6, Vec3(8, 2, 2.5)),
  };
  std::vector<Joint> crane;
  crane.push_back(revolute("slew", Vec3(0, 0, 1.4), Vec3::UnitZ(), -3.14, 3.14, 0.8,
                           {make_box(2.0, 0.2, 0.2, Vec3(1.0, 0, 0))}));
  crane.push_back(revolute("luff", Vec3(2.0, 0, 0), Vec3::UnitY(), -1.5, 1.5, 1.0,
                           {make_box(0.2, 0.2, 1.0, Vec3(0, 0, -0.5))}));
  sc.robot_models["crane"] =
      std::make_shared<RobotModel>("crane", RobotKind::kSerialChain, std::vector<Shape>{},
                                   std::move(crane), Eigen::Vector2d(0.8, 1.0));
  sc.robot_models["agv"] = std::make_shared<RobotModel>(
      "agv", RobotKind::kPlanar, std::vector<Shape>{make_box(0.8, 0.6, 0.5, Vec3(0, 0, 0.25))},
      std::vector<Joint>{}, Eigen::Vector3d(1.0, 1.0, 1.5));
  sc.robot_models["drone"] = std::make_shared<RobotModel>(
      "drone", RobotKind::kFreeFlyer, std::vector<Shape>{make_sphere(0.3, Vec3::Zero())},
      std::vector<Joint>{}, Eigen::Vector4d(2.0, 2.0, 1.0, 3.0));
  Pose crane_base;
  crane_base.xyz = Vec3(5, 4, 0);
  sc.agents = {
      agent("crane-1", "crane", make_config({0, 0}), make_config({2.5, 0.3}), crane_base),
      agent("agv-1", "agv", make_config({1, 1, 0}), make_config({9, 7, 1.57})),
      agent("drone-1", "drone", make_config({1, 7, 2.5, 0}), make_config({9, 1, 1.2, 0})),
  };
  sc.planner = paper_options(64);
  return sc;
}

Scenario scenario(int number, int size, CrossingLayout layout) {
  switch (number) {
    case 1:
      return crossing(size, layout);
    case 2:
      return arms(size);
    case 3:
      return heterogeneous();
    default:
      throw std::invalid_argument("[mrmp::paper::scenario] scenarios are 1, 2 and 3, got " +
                                  std::to_string(number));
  }
}

}  // namespace mrmp::paper
