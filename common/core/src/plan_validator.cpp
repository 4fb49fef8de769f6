#include "mrmp/core/plan_validator.h"

#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "mrmp/core/collision.h"
#include "mrmp/core/geometry.h"
#include "mrmp/core/input_checks.h"
#include "mrmp/core/robot_model.h"

namespace mrmp {
namespace {

// The turn between two yaws: angle.h's shortest_turn (IEEE remainder), on
// purpose not RobotModel::difference or wrap_angle, so that a wrapping bug
// in the planner's arithmetic does not pass unnoticed by sharing it.

// Timed kinds, in their tie-breaking order.
enum Rank : int {
  kStartTime,
  kStartMismatch,
  kGoalMismatch,
  kTimeDecreasing,
  kVelocity,
  kJointLimit,
  kBounds,
  kObstacle,
  kRobotCollision,
};

const char* rank_kind(Rank r) {
  switch (r) {
    case kStartTime:
      return "start_time";
    case kStartMismatch:
      return "start_mismatch";
    case kGoalMismatch:
      return "goal_mismatch";
    case kTimeDecreasing:
      return "time_decreasing";
    case kVelocity:
      return "velocity";
    case kJointLimit:
      return "joint_limit";
    case kBounds:
      return "bounds";
    case kObstacle:
      return "obstacle";
    case kRobotCollision:
      return "robot_collision";
  }
  return "?";
}

std::string num(double x) {
  std::ostringstream os;
  os << std::setprecision(6) << x;
  return os.str();
}

std::string vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::ostringstream os;
  os << std::setprecision(6) << '[';
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << ']';
  return os.str();
}

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

Violation make_violation(const std::string& kind, double t, const std::string& agent,
                         const std::string& other, const std::string& detail) {
  Violation v;
  v.kind = kind;
  v.t = t;
  v.agent = agent;
  v.other = other;
  v.message = kind + " at t=" + num(t) + " s: " + detail;
  return v;
}

// b - a per dimension, wrapped dimensions by the shortest turn.
Config config_delta(const RobotModel& model, const Config& a, const Config& b) {
  Config d = b - a;
  for (int i = 0; i < d.size(); ++i) {
    if (model.is_wrapped(i)) d[i] = shortest_turn(d[i]);
  }
  return d;
}

// Index of the first dimension where a and b differ by more than tol, or -1.
int first_difference(const RobotModel& model, const Config& a, const Config& b, double tol) {
  const Config d = config_delta(model, a, b);
  for (int i = 0; i < d.size(); ++i) {
    if (std::abs(d[i]) > tol) return i;
  }
  return -1;
}

// Exact world bounds of a placed shape. Kept separate from mrmp::world_aabb for
// the same reason as shortest_turn.
Aabb placed_bounds(const Shape& s, const Transform& world) {
  const Vec3 c = world.translation();
  const Eigen::Matrix3d& r = world.linear();
  Vec3 half = Vec3::Zero();
  switch (s.kind) {
    case ShapeKind::kBox:
      half = r.cwiseAbs() * (0.5 * s.size);
      break;
    case ShapeKind::kSphere:
      half = Vec3::Constant(s.radius);
      break;
    case ShapeKind::kCylinder: {
      // The end discs contribute radius * sin(angle to the world axis), the
      // axis itself half the length times the cosine.
      const Vec3 axis = r.col(2);
      for (int i = 0; i < 3; ++i) {
        const double c2 = axis[i] * axis[i];
        half[i] =
            s.radius * std::sqrt(std::max(0.0, 1.0 - c2)) + 0.5 * s.length * std::abs(axis[i]);
      }
      break;
    }
    case ShapeKind::kMesh: {
      if (!s.mesh || s.mesh->vertices.empty()) return {c, c};
      Aabb box{Vec3::Constant(std::numeric_limits<double>::infinity()),
               Vec3::Constant(-std::numeric_limits<double>::infinity())};
      for (const Vec3& v : s.mesh->vertices) {
        const Vec3 p = world * v.cwiseProduct(s.scale);
        box.min = box.min.cwiseMin(p);
        box.max = box.max.cwiseMax(p);
      }
      return box;
    }
  }
  return {c - half, c + half};
}

bool boxes_overlap(const Aabb& a, const Aabb& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

bool inside(const Aabb& outer, const Aabb& inner, double tol) {
  return (inner.min.array() >= outer.min.array() - tol).all() &&
         (inner.max.array() <= outer.max.array() + tol).all();
}

bool narrow_phase(const FclGeometry& a, const Transform& ta, const FclGeometry& b,
                  const fcl::Transform3d& tb) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(a.get(), to_fcl(ta), b.get(), tb, request, result);
  return result.isCollision();
}

struct Obstacle {
  const Shape* shape;
  FclGeometry geometry;
  fcl::Transform3d transform;
  Aabb box;
};

// One agent during sampling: its path up to the first time reversal and its
// placement at the current sample.
struct Traveller {
  const Agent* agent = nullptr;
  const RobotModel* model = nullptr;
  const std::vector<Waypoint>* waypoints = nullptr;
  size_t end = 0;  // waypoints [0, end) have non-decreasing times
  const std::vector<FclGeometry>* geometries = nullptr;
  Transform base = Transform::Identity();
  size_t cursor = 0;  // waypoints[cursor].t <= the current sample, once past the first
  Config q;
  std::vector<Transform> transforms;
  std::vector<Aabb> boxes;
  Aabb box;

  // Samples come in increasing time, so the cursor only moves forward.
  void place(double t) {
    const std::vector<Waypoint>& w = *waypoints;
    if (t <= w[0].t) {
      q = w[0].q;
    } else {
      while (cursor + 1 < end && w[cursor + 1].t <= t) ++cursor;
      if (cursor + 1 >= end) {
        q = w[end - 1].q;  // arrived: stays at its last waypoint
      } else {
        const Waypoint& a = w[cursor];
        const Waypoint& b = w[cursor + 1];
        const double s = (t - a.t) / (b.t - a.t);
        q = a.q + s * config_delta(*model, a.q, b.q);
      }
    }
    model->shape_transforms(q, base, &transforms);
    const auto& shapes = model->shapes();
    boxes.resize(shapes.size());
    box = Aabb{Vec3::Constant(std::numeric_limits<double>::infinity()),
               Vec3::Constant(-std::numeric_limits<double>::infinity())};
    for (size_t i = 0; i < shapes.size(); ++i) {
      boxes[i] = placed_bounds(shapes[i].shape, transforms[i]);
      box.min = box.min.cwiseMin(boxes[i].min);
      box.max = box.max.cwiseMax(boxes[i].max);
    }
  }
};

struct Candidate {
  double t;
  int rank;
  size_t agent;
  Violation violation;
};

std::string shape_label(const std::vector<AttachedShape>& shapes, size_t i) {
  return "shape " + std::to_string(i) + " (" + to_string(shapes[i].shape.kind) + ")";
}

// A structural or unusable-input violation: the report, before any sampling.
ValidationReport structural(const std::string& kind, const std::string& agent,
                            const std::string& detail) {
  ValidationReport report;
  report.violation = make_violation(kind, 0.0, agent, "", detail);
  return report;
}

std::optional<ValidationReport> check_options(const ValidationOptions& options) {
  const double tol = options.tolerance;
  if (!(tol >= 0.0) || !std::isfinite(tol)) {
    return structural("invalid_options", "", "tolerance must be finite and >= 0, got " + num(tol));
  }
  if (!(options.sample_dt >= 0.0) || !std::isfinite(options.sample_dt)) {
    return structural("invalid_options", "",
                      "sample_dt must be finite and >= 0, got " + num(options.sample_dt));
  }
  return std::nullopt;
}

// The scenario's numbers, ids and models; each agent's index by id into
// `index_of`, its model into `models`.
std::optional<ValidationReport> check_scenario(const Scenario& scenario,
                                               std::map<std::string, size_t>* index_of,
                                               std::vector<const RobotModel*>* models) {
  const std::vector<Agent>& agents = scenario.agents;
  const size_t n = agents.size();
  const std::string in_scenario = "scenario " + quoted(scenario.source) + ": ";
  if (auto e = check_workspace(scenario.workspace)) {
    return structural("invalid_scenario", "", in_scenario + e->message);
  }
  for (size_t i = 0; i < n; ++i) {
    const Agent& a = agents[i];
    const std::string field = "agents[" + std::to_string(i) + "]";
    if (!index_of->emplace(a.id, i).second) {
      return structural("invalid_scenario", a.id,
                        in_scenario + field + ".id: duplicate agent id " + quoted(a.id));
    }
    auto it = scenario.robot_models.find(a.model);
    if (it == scenario.robot_models.end() || !it->second) {
      return structural("invalid_scenario", a.id,
                        in_scenario + field + ".model: agent " + quoted(a.id) +
                            " names unknown model " + quoted(a.model));
    }
    (*models)[i] = it->second.get();
    const RobotModel& model = *(*models)[i];
    if (auto e = check_model(model, a.model)) {
      return structural("invalid_scenario", a.id, in_scenario + e->message);
    }
    const long dof = model.dof();
    if (a.start.size() != dof || a.goal.size() != dof) {
      return structural("invalid_scenario", a.id,
                        in_scenario + field + ".start/goal: agent " + quoted(a.id) +
                            " start/goal size does not match the " + std::to_string(dof) +
                            " degrees of freedom of model " + quoted(a.model));
    }
    for (const char* which : {"start", "goal"}) {
      const Config& q = std::string(which) == "start" ? a.start : a.goal;
      if (auto e = check_config(model, q, i, which, a.id)) {
        return structural("invalid_scenario", a.id, in_scenario + e->message);
      }
    }
    if (!in_range(a.base.xyz) || !angle_in_range(a.base.rpy.x()) ||
        !angle_in_range(a.base.rpy.y()) || !angle_in_range(a.base.rpy.z())) {
      return structural("invalid_scenario", a.id,
                        in_scenario + field + ".base must be finite, xyz within " +
                            num(kMaxCoordinate) + " m and rpy within " + num(kMaxAngle) + " rad");
    }
  }
  return std::nullopt;
}

// The plan's status and time step; the sampling step into `dt`.
std::optional<ValidationReport> check_plan_header(const Plan& plan,
                                                  const ValidationOptions& options, double* dt) {
  if (plan.status != Status::kSolved) {
    std::string detail =
        std::string("plan status is '") + to_string(plan.status) + "', not 'solved'";
    if (plan.error) detail += " (" + plan.error->code + ": " + plan.error->message + ")";
    return structural("not_solved", "", detail);
  }
  if (!(plan.time_step > 0.0) || !std::isfinite(plan.time_step)) {
    return structural(
        "invalid_plan", "",
        "time_step must be a positive finite number of seconds, got " + num(plan.time_step));
  }
  *dt = options.sample_dt > 0.0 ? options.sample_dt : plan.time_step / 10.0;
  if (!(*dt > 0.0) || !std::isfinite(*dt)) {
    return structural("invalid_plan", "",
                      "time_step " + num(plan.time_step) + " gives no usable sampling step");
  }
  return std::nullopt;
}

// Each agent's one path in the plan, into `paths` (by the agent's index).
std::optional<ValidationReport> match_paths(const Plan& plan, const std::vector<Agent>& agents,
                                            const std::map<std::string, size_t>& index_of,
                                            std::vector<const AgentPath*>* paths) {
  const size_t n = agents.size();
  std::optional<std::pair<std::string, std::string>> unknown;  // id, detail
  for (size_t p = 0; p < plan.agents.size(); ++p) {
    const AgentPath& path = plan.agents[p];
    auto it = index_of.find(path.id);
    if (it == index_of.end()) {
      if (!unknown) {
        unknown.emplace(path.id, "plan path " + std::to_string(p) + " is for agent " +
                                     quoted(path.id) + ", which the scenario does not have");
      }
    } else if ((*paths)[it->second]) {
      if (!unknown) {
        unknown.emplace(path.id, "agent " + quoted(path.id) + " has a second path (plan path " +
                                     std::to_string(p) + ")");
      }
    } else {
      (*paths)[it->second] = &path;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (!(*paths)[i]) {
      return structural("missing_agent", agents[i].id,
                        "agent " + quoted(agents[i].id) + " has no path in the plan");
    }
  }
  if (unknown) return structural("unknown_agent", unknown->first, unknown->second);
  return std::nullopt;
}

// The waypoints' dimensions, finiteness and angles, and that there are some.
std::optional<ValidationReport> check_waypoint_values(const Plan& plan,
                                                      const std::vector<Agent>& agents,
                                                      const std::vector<const RobotModel*>& models,
                                                      const std::vector<const AgentPath*>& paths) {
  const size_t n = agents.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& w = paths[i]->waypoints;
    for (size_t k = 0; k < w.size(); ++k) {
      if (w[k].q.size() != models[i]->dof()) {
        return structural("wrong_dimension", agents[i].id,
                          "agent " + quoted(agents[i].id) + " waypoint " + std::to_string(k) +
                              " has " + std::to_string(w[k].q.size()) + " values, model " +
                              quoted(models[i]->name()) + " (" + to_string(models[i]->kind()) +
                              ") has " + std::to_string(models[i]->dof()) + " degrees of freedom");
      }
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const auto& w = paths[i]->waypoints;
    for (size_t k = 0; k < w.size(); ++k) {
      if (!std::isfinite(w[k].t) || !w[k].q.allFinite()) {
        return structural("non_finite", agents[i].id,
                          "agent " + quoted(agents[i].id) + " waypoint " + std::to_string(k) +
                              " has t=" + num(w[k].t) + " q=" + vec(w[k].q));
      }
    }
  }
  // The angle convention (angle.h): yaws and joints within kMaxAngle.
  std::map<const AgentPath*, size_t> plan_index;
  for (size_t p = 0; p < plan.agents.size(); ++p) plan_index.emplace(&plan.agents[p], p);
  for (size_t i = 0; i < n; ++i) {
    const auto& w = paths[i]->waypoints;
    const RobotModel& model = *models[i];
    for (size_t k = 0; k < w.size(); ++k) {
      for (Eigen::Index j = 0; j < w[k].q.size(); ++j) {
        const bool angle = model.is_wrapped(static_cast<int>(j)) || !model.is_mobile();
        if (!angle || angle_in_range(w[k].q[j])) continue;
        return structural("invalid_plan", agents[i].id,
                          "agents[" + std::to_string(plan_index[paths[i]]) + "].waypoints[" +
                              std::to_string(k) + "].q[" + std::to_string(j) +
                              "] = " + num(w[k].q[j]) + ": an angle must be within " +
                              num(kMaxAngle) + " rad");
      }
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (paths[i]->waypoints.empty()) {
      return structural("empty_path", agents[i].id,
                        "agent " + quoted(agents[i].id) + " has no waypoints");
    }
  }
  return std::nullopt;
}

// The per-waypoint violations found so far: only the earliest is kept.
class Earliest {
 public:
  explicit Earliest(const std::vector<Agent>& agents) : agents_(agents) {}

  void offer(double t, Rank rank, size_t agent, const std::string& detail) {
    if (best_ && std::make_tuple(best_->t, best_->rank, best_->agent) <=
                     std::make_tuple(t, static_cast<int>(rank), agent)) {
      return;
    }
    best_ = Candidate{t, rank, agent,
                      make_violation(rank_kind(rank), t, agents_[agent].id, "", detail)};
  }
  const std::optional<Candidate>& best() const { return best_; }

 private:
  const std::vector<Agent>& agents_;
  std::optional<Candidate> best_;
};

// Agent i's start, goal and time order. Returns the end of its waypoints
// with non-decreasing times.
size_t check_ends_and_order(size_t i, const Agent& agent, const RobotModel& model,
                            const std::vector<Waypoint>& w, double tol, Earliest* earliest) {
  const std::string who = "agent " + quoted(agent.id);
  // A path that starts late or elsewhere is wrong from the very beginning.
  const double t_start = std::min(0.0, w[0].t);
  if (std::abs(w[0].t) > tol) {
    earliest->offer(t_start, kStartTime, i, who + " path starts at t=" + num(w[0].t) + ", not 0");
  }
  if (int d = first_difference(model, agent.start, w[0].q, tol); d >= 0) {
    earliest->offer(t_start, kStartMismatch, i,
                    who + " first waypoint q=" + vec(w[0].q) + " is not the start " +
                        vec(agent.start) + " (dimension " + std::to_string(d) + ")");
  }

  size_t end = w.size();
  for (size_t k = 1; k < w.size(); ++k) {
    if (w[k].t < w[k - 1].t) {
      end = k;
      break;
    }
  }

  double t_last = w[0].t;
  for (const Waypoint& p : w) t_last = std::max(t_last, p.t);
  if (int d = first_difference(model, agent.goal, w.back().q, tol); d >= 0) {
    earliest->offer(t_last, kGoalMismatch, i,
                    who + " last waypoint q=" + vec(w.back().q) + " is not the goal " +
                        vec(agent.goal) + " (dimension " + std::to_string(d) + ")");
  }
  if (end < w.size()) {
    earliest->offer(w[end - 1].t, kTimeDecreasing, i,
                    who + " waypoint " + std::to_string(end) + " at t=" + num(w[end].t) +
                        " comes after waypoint " + std::to_string(end - 1) +
                        " at t=" + num(w[end - 1].t));
  }
  return end;
}

// Agent i's speed on its segments up to `end`: the first too fast.
void check_velocity(size_t i, const std::string& who, const RobotModel& model,
                    const std::vector<Waypoint>& w, size_t end, double tol, Earliest* earliest) {
  const Eigen::VectorXd& vmax = model.max_velocity();
  bool too_fast = false;
  for (size_t k = 1; k < end && !too_fast; ++k) {
    const double span = w[k].t - w[k - 1].t;
    const Config d = config_delta(model, w[k - 1].q, w[k].q);
    for (int j = 0; j < d.size(); ++j) {
      const double step = std::abs(d[j]);
      const std::string seg = who + " segment " + std::to_string(k - 1) + "->" + std::to_string(k) +
                              " (t=" + num(w[k - 1].t) + ".." + num(w[k].t) + ") dimension " +
                              std::to_string(j);
      if (span == 0.0) {
        if (step > tol) {
          earliest->offer(w[k - 1].t, kVelocity, i,
                          seg + " jumps by " + num(step) + " in zero time");
          too_fast = true;
          break;
        }
      } else if (step / span > vmax[j] * (1.0 + tol) + tol) {
        earliest->offer(
            w[k - 1].t, kVelocity, i,
            seg + " moves at " + num(step / span) + ", above max_velocity " + num(vmax[j]));
        too_fast = true;
        break;
      }
    }
  }
}

// A serial chain's joint limits on its waypoints up to `end`: the first
// waypoint beyond them, at the earliest crossing into it.
void check_joint_limits(size_t i, const std::string& who, const RobotModel& model,
                        const std::vector<Waypoint>& w, size_t end, double tol,
                        Earliest* earliest) {
  const auto& joints = model.joints();
  for (size_t k = 0; k < end; ++k) {
    // Earliest crossing along the segment into waypoint k; joints do not
    // wrap, so a segment between in-limit waypoints stays in limits.
    double s_best = 2.0;
    int j_best = -1;
    for (size_t j = 0; j < joints.size(); ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      const double q = w[k].q[jj];
      double limit = 0.0;
      if (q > joints[j].upper + tol) {
        limit = joints[j].upper;
      } else if (q < joints[j].lower - tol) {
        limit = joints[j].lower;
      } else {
        continue;
      }
      double s = 0.0;
      if (k > 0) {
        const double q0 = w[k - 1].q[jj];
        s = std::clamp((limit - q0) / (q - q0), 0.0, 1.0);
      }
      if (s < s_best) {
        s_best = s;
        j_best = static_cast<int>(j);
      }
    }
    if (j_best >= 0) {
      const Joint& joint = joints[static_cast<size_t>(j_best)];
      const double t = k == 0 ? w[0].t : w[k - 1].t + s_best * (w[k].t - w[k - 1].t);
      earliest->offer(t, kJointLimit, i,
                      who + " joint " + std::to_string(j_best) +
                          (joint.name.empty() ? "" : " " + quoted(joint.name)) + " reaches " +
                          num(w[k].q[j_best]) + " at waypoint " + std::to_string(k) +
                          ", outside its limits [" + num(joint.lower) + ", " + num(joint.upper) +
                          "]");
      break;
    }
  }
}

// The team for sampling, each agent's geometries made once per model (in
// `geometry_cache`, which must outlive the team); the latest consistent
// waypoint time over the team into `horizon`.
std::vector<Traveller> make_travellers(
    const std::vector<Agent>& agents, const std::vector<const RobotModel*>& models,
    const std::vector<const AgentPath*>& paths, const std::vector<size_t>& ends,
    std::map<const RobotModel*, std::vector<FclGeometry>>* geometry_cache, double* horizon) {
  const size_t n = agents.size();
  std::vector<Traveller> team(n);
  for (size_t i = 0; i < n; ++i) {
    Traveller& tr = team[i];
    tr.agent = &agents[i];
    tr.model = models[i];
    tr.waypoints = &paths[i]->waypoints;
    tr.end = ends[i];
    tr.base = agents[i].base.transform();
    auto [it, fresh] = geometry_cache->try_emplace(models[i]);
    if (fresh) {
      for (const AttachedShape& a : models[i]->shapes())
        it->second.push_back(make_fcl_geometry(a.shape));
    }
    tr.geometries = &it->second;
    *horizon = std::max(*horizon, (*tr.waypoints)[tr.end - 1].t);
  }
  return team;
}

std::vector<Obstacle> make_obstacles(const Workspace& workspace) {
  std::vector<Obstacle> obstacles;
  for (const Shape& s : workspace.obstacles) {
    const Transform pose = s.pose.transform();
    obstacles.push_back({&s, make_fcl_geometry(s), to_fcl(pose), placed_bounds(s, pose)});
  }
  return obstacles;
}

// At one sample instant t: the first shape outside the workspace bounds.
std::optional<Violation> bounds_violation(double t, const std::vector<Traveller>& team,
                                          const Aabb& bounds, double tol) {
  for (size_t a = 0; a < team.size(); ++a) {
    const Traveller& tr = team[a];
    const auto& shapes = tr.model->shapes();
    for (size_t s = 0; s < shapes.size(); ++s) {
      if (inside(bounds, tr.boxes[s], tol)) continue;
      return make_violation(rank_kind(kBounds), t, tr.agent->id, "",
                            "agent " + quoted(tr.agent->id) + " at q=" + vec(tr.q) + ": " +
                                shape_label(shapes, s) + " spans " + vec(tr.boxes[s].min) + ".." +
                                vec(tr.boxes[s].max) + ", outside the workspace " +
                                vec(bounds.min) + ".." + vec(bounds.max));
    }
  }
  return std::nullopt;
}

// At one sample instant t: the first shape touching an obstacle.
std::optional<Violation> obstacle_violation(double t, const std::vector<Traveller>& team,
                                            const std::vector<Obstacle>& obstacles) {
  for (size_t a = 0; a < team.size(); ++a) {
    const Traveller& tr = team[a];
    if (obstacles.empty()) break;
    const auto& shapes = tr.model->shapes();
    for (size_t s = 0; s < shapes.size(); ++s) {
      for (size_t o = 0; o < obstacles.size(); ++o) {
        const Obstacle& ob = obstacles[o];
        if (!boxes_overlap(tr.boxes[s], ob.box)) continue;
        if (!narrow_phase((*tr.geometries)[s], tr.transforms[s], ob.geometry, ob.transform)) {
          continue;
        }
        return make_violation(rank_kind(kObstacle), t, tr.agent->id, "",
                              "agent " + quoted(tr.agent->id) + " at q=" + vec(tr.q) + ": " +
                                  shape_label(shapes, s) + " touches obstacle " +
                                  std::to_string(o) + " (" + to_string(ob.shape->kind) + " at " +
                                  vec(ob.shape->pose.xyz) + ")");
      }
    }
  }
  return std::nullopt;
}

// At one sample instant t: the first pair of agents that touch, the pairs
// tested counted in `pair_checks`.
std::optional<Violation> robot_collision(double t, const std::vector<Traveller>& team,
                                         long* pair_checks) {
  const size_t n = team.size();
  for (size_t a = 0; a < n; ++a) {
    const Traveller& ta = team[a];
    const auto& sa = ta.model->shapes();
    for (size_t b = a + 1; b < n; ++b) {
      const Traveller& tb = team[b];
      ++*pair_checks;
      if (!boxes_overlap(ta.box, tb.box)) continue;
      const auto& sb = tb.model->shapes();
      for (size_t i = 0; i < sa.size(); ++i) {
        for (size_t j = 0; j < sb.size(); ++j) {
          if (!boxes_overlap(ta.boxes[i], tb.boxes[j])) continue;
          if (!narrow_phase((*ta.geometries)[i], ta.transforms[i], (*tb.geometries)[j],
                            to_fcl(tb.transforms[j]))) {
            continue;
          }
          return make_violation(rank_kind(kRobotCollision), t, ta.agent->id, tb.agent->id,
                                "agents " + quoted(ta.agent->id) + " at q=" + vec(ta.q) + " and " +
                                    quoted(tb.agent->id) + " at q=" + vec(tb.q) + " touch (" +
                                    shape_label(sa, i) + " of " + quoted(ta.agent->id) + ", " +
                                    shape_label(sb, j) + " of " + quoted(tb.agent->id) + ")");
        }
      }
    }
  }
  return std::nullopt;
}

// Geometry at every sample instant, up to the earliest waypoint problem
// `best` (which is the answer when the geometry finds nothing before it).
ValidationReport check_geometry(const Scenario& scenario, const ValidationOptions& options,
                                double dt, const std::vector<const RobotModel*>& models,
                                const std::vector<const AgentPath*>& paths,
                                const std::vector<size_t>& ends,
                                const std::optional<Candidate>& best) {
  ValidationReport report;
  const double t_limit = best ? best->t : std::numeric_limits<double>::infinity();
  std::map<const RobotModel*, std::vector<FclGeometry>> geometry_cache;
  double horizon = 0.0;
  std::vector<Traveller> team =
      make_travellers(scenario.agents, models, paths, ends, &geometry_cache, &horizon);
  const std::vector<Obstacle> obstacles = make_obstacles(scenario.workspace);
  const Aabb& bounds = scenario.workspace.bounds;

  // The small slack keeps T/dt = 300.0000000001 from adding a sample that would
  // only repeat T.
  const double steps = horizon > 0.0 ? std::ceil(horizon / dt - 1e-9) : 0.0;
  // Only the samples before the earliest waypoint problem are taken.
  const double needed = t_limit < horizon ? std::ceil(std::max(0.0, t_limit) / dt) : steps;
  if (!(needed + 1 <= static_cast<double>(kMaxValidationSamples))) {
    report.violation = make_violation(
        "too_many_samples", 0.0, "", "",
        "the plan's horizon of " + num(horizon) + " s at a sampling step of " + num(dt) +
            " s (sample_dt" + (options.sample_dt > 0.0 ? "" : " = time_step / 10") + ") needs " +
            num(needed + 1) + " samples, above the cap of " +
            std::to_string(kMaxValidationSamples) + " (kMaxValidationSamples)");
    return report;
  }
  const long last = static_cast<long>(std::min(steps, static_cast<double>(kMaxValidationSamples)));

  for (long k = 0; k <= last; ++k) {
    const double t = k == last ? horizon : static_cast<double>(k) * dt;
    // At equal times the per-waypoint kinds rank first.
    if (t >= t_limit) break;
    ++report.samples;
    for (Traveller& tr : team) tr.place(t);
    report.violation = bounds_violation(t, team, bounds, options.tolerance);
    if (!report.violation) report.violation = obstacle_violation(t, team, obstacles);
    if (!report.violation) report.violation = robot_collision(t, team, &report.pair_checks);
    if (report.violation) return report;
  }

  if (best) report.violation = best->violation;
  return report;
}

}  // namespace

ValidationReport validate_plan(const Scenario& scenario, const Plan& plan,
                               const ValidationOptions& options) {
  // --- Unusable input: options, then the scenario, never an exception. ---
  if (auto r = check_options(options)) return *r;
  const std::vector<Agent>& agents = scenario.agents;
  const size_t n = agents.size();
  std::map<std::string, size_t> index_of;
  std::vector<const RobotModel*> models(n, nullptr);
  if (auto r = check_scenario(scenario, &index_of, &models)) return *r;

  // --- Structural checks, in the documented order. ---
  double dt = 0.0;
  if (auto r = check_plan_header(plan, options, &dt)) return *r;
  std::vector<const AgentPath*> paths(n, nullptr);
  if (auto r = match_paths(plan, agents, index_of, &paths)) return *r;
  if (auto r = check_waypoint_values(plan, agents, models, paths)) return *r;

  // --- Per-waypoint checks; only the earliest candidate is kept. ---
  const double tol = options.tolerance;
  Earliest earliest(agents);
  std::vector<size_t> ends(n);
  for (size_t i = 0; i < n; ++i) {
    const RobotModel& model = *models[i];
    const std::string who = "agent " + quoted(agents[i].id);
    const auto& w = paths[i]->waypoints;
    ends[i] = check_ends_and_order(i, agents[i], model, w, tol, &earliest);
    check_velocity(i, who, model, w, ends[i], tol, &earliest);
    if (model.kind() == RobotKind::kSerialChain) {
      check_joint_limits(i, who, model, w, ends[i], tol, &earliest);
    }
  }

  // --- Geometry at every sample instant, up to the earliest waypoint problem. ---
  return check_geometry(scenario, options, dt, models, paths, ends, earliest.best());
}

}  // namespace mrmp
