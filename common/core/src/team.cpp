#include "mrmp/core/team.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <thread>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "mrmp/core/hash.h"
#include "mrmp/core/input_checks.h"
#include "mrmp/core/space_time_search.h"

namespace mrmp {

std::string roadmap_key(const Agent& agent, const RobotModel& model, double time_step) {
  std::ostringstream key;
  key.precision(17);
  key << model.name();
  if (!model.is_mobile()) {
    key << "@" << agent.base.xyz.transpose() << "/" << agent.base.rpy.transpose();
  }
  key << "#dt=" << time_step;
  return key.str();
}

namespace {

PlanError invalid(std::string code, std::string message, std::string agent = "") {
  return PlanError{std::move(code), std::move(message), std::move(agent)};
}

}  // namespace

Status status_for_error(const std::string& code) {
  if (code == "infeasible" || code == "goal_collision" || code == "goal_in_collision")
    return Status::kInfeasible;
  if (code == "timeout" || code == "resource_limit") return Status::kTimeout;
  if (code == "cancelled") return Status::kCancelled;
  if (code == "internal_error") return Status::kInternalError;
  return Status::kInvalidRequest;
}

Plan failed_plan(Status status, PlanError error) {
  Plan p;
  p.status = status;
  p.error = std::move(error);
  return p;
}

std::optional<PlanError> Team::check_request(const Scenario& sc, const RequestLimits& limits,
                                             const Termination* termination,
                                             std::shared_ptr<const CollisionWorld>* world_io) {
  const PlannerOptions& o = sc.planner;
  const StopFn stop = termination ? termination->fn() : StopFn{};
  auto stopped = [&](const std::string& what) {
    const Status st = termination->stop_status();
    return invalid(to_string(st), std::string("stopped while ") + what + " (planner.time_limit " +
                                      std::to_string(o.time_limit) + " s)");
  };
  if (sc.agents.empty()) return invalid("empty_team", "the team has no agents");
  if (static_cast<int>(sc.agents.size()) > limits.max_agents) {
    return invalid("team_too_large", "team of " + std::to_string(sc.agents.size()) +
                                         " agents exceeds the limit of " +
                                         std::to_string(limits.max_agents));
  }
  if (!std::isfinite(o.time_step) || o.time_step < limits.min_time_step) {
    return invalid("invalid_option",
                   "planner.time_step must be at least " + std::to_string(limits.min_time_step));
  }
  if (!std::isfinite(o.time_limit) || o.time_limit <= 0) {
    return invalid("invalid_time_limit", "planner.time_limit must be a positive number of seconds");
  }
  if (o.time_limit > limits.max_time_limit) {
    return invalid("time_limit_exceeded", "planner.time_limit must be in (0, " +
                                              std::to_string(limits.max_time_limit) + "] seconds");
  }
  if (o.conflict_tree_limit < 1 || o.neighbors < 1 || o.roadmap_samples < 1 ||
      o.growth_samples < 1) {
    return invalid("invalid_option",
                   "conflict_tree_limit, neighbors and sample counts must be positive");
  }
  // Upper bounds: the daemon's, so that one request cannot ask for unbounded work.
  for (const auto& [name, value, bound] :
       {std::tuple<const char*, long, long>{"roadmap_samples", o.roadmap_samples,
                                            limits.max_roadmap_samples},
        {"growth_samples", o.growth_samples, limits.max_growth_samples},
        {"neighbors", o.neighbors, limits.max_neighbors},
        {"conflict_tree_limit", o.conflict_tree_limit, limits.max_conflict_tree_limit},
        {"certify_limit", o.certify_limit, limits.max_certify_limit},
        {"improve_rounds", o.improve_rounds, limits.max_improve_rounds}}) {
    if (value > bound) {
      return invalid("invalid_option", std::string("planner.") + name + " must be at most " +
                                           std::to_string(bound) + ", got " +
                                           std::to_string(value));
    }
  }
  if (!std::isfinite(o.suboptimality) || o.suboptimality < 1.0 ||
      !std::isfinite(o.low_level_suboptimality) || o.low_level_suboptimality < 1.0 ||
      o.certify_limit < 0 || o.improve_rounds < 0) {
    return invalid("invalid_option",
                   "planner.suboptimality and low_level_suboptimality must be at least 1, and "
                   "certify_limit and improve_rounds not negative");
  }
  if (o.split_interval < 1 || o.split_interval > kMaxSplitInterval) {
    return invalid("invalid_option", "planner.split_interval must be 1 to " +
                                         std::to_string(kMaxSplitInterval) + " steps, got " +
                                         std::to_string(o.split_interval));
  }
  // Options counted in threads: 1 to kMaxPlannerThreads.
  for (const auto& [name, value] : {std::pair<const char*, int>{"threads", o.threads},
                                    std::pair<const char*, int>{"portfolio", o.portfolio}}) {
    if (value < 1 || value > kMaxPlannerThreads) {
      return invalid("invalid_option", std::string("planner.") + name + " must be 1 to " +
                                           std::to_string(kMaxPlannerThreads) + ", got " +
                                           std::to_string(value));
    }
  }
  const Workspace& ws = sc.workspace;
  if (auto e = check_workspace(ws)) return e;
  // Models and agents before the collision world, the heavy part: a request
  // refused for its numbers is refused at once.
  for (size_t i = 0; i < sc.agents.size(); ++i) {
    const Agent& a = sc.agents[i];
    auto it = sc.robot_models.find(a.model);
    if (it == sc.robot_models.end() || !it->second)
      return invalid("unknown_model", "unknown robot model '" + a.model + "'", a.id);
    const RobotModel& m = *it->second;
    if (auto e = check_model(m, a.model)) {
      e->agent = a.id;
      return e;
    }
    if (a.start.size() != m.dof() || a.goal.size() != m.dof()) {
      return invalid(
          "wrong_dimension",
          "start and goal need " + std::to_string(m.dof()) + " values for model '" + m.name() + "'",
          a.id);
    }
    if (!a.start.allFinite() || !a.goal.allFinite() || !a.base.xyz.allFinite() ||
        !a.base.rpy.allFinite()) {
      return invalid("non_finite", "start, goal and base must be finite", a.id);
    }
    if (auto e = check_config(m, a.start, i, "start", a.id)) return e;
    if (auto e = check_config(m, a.goal, i, "goal", a.id)) return e;
    // The plan's discretization: the straight motion alone, at full speed,
    // must fit in kMaxPlanSteps steps (its waypoints, and the validator's
    // samples, are counted in them).
    const double steps = m.motion_time(a.start, a.goal) / o.time_step;
    if (!(steps <= kMaxPlanSteps)) {
      return invalid("invalid_option",
                     "planner.time_step " + std::to_string(o.time_step) + " s: agents[" +
                         std::to_string(i) + "] needs at least " + std::to_string(steps) +
                         " steps from start to goal, above the cap of " +
                         std::to_string(kMaxPlanSteps) + " steps per plan",
                     a.id);
    }
    const std::string base = "agents[" + std::to_string(i) + "].base";
    if (!in_range(a.base.xyz))
      return invalid("invalid_option",
                     base + ".xyz must be within " + std::to_string(kMaxCoordinate) + " m", a.id);
    for (int k = 0; k < 3; ++k) {
      if (!angle_in_range(a.base.rpy[k]))
        return invalid("invalid_option",
                       base + ".rpy[" + std::to_string(k) + "] must be within " +
                           std::to_string(kMaxAngle) + " rad",
                       a.id);
    }
  }
  if (stop && stop()) return stopped("checking the request");
  std::shared_ptr<const CollisionWorld> world = world_io ? *world_io : nullptr;
  if (!world) {
    world = termination ? std::make_shared<const CollisionWorld>(ws, stop, termination->deadline())
                        : std::make_shared<const CollisionWorld>(ws);
    if (!world->complete()) return stopped("building the collision world");
    if (world_io) *world_io = world;
  }
  std::vector<std::shared_ptr<const MountedRobot>> robots;
  for (size_t i = 0; i < sc.agents.size(); ++i) {
    const Agent& a = sc.agents[i];
    const auto it = sc.robot_models.find(a.model);
    auto robot = std::make_shared<const MountedRobot>(it->second, a.base);
    ValidityChecker checker(world, robot);
    const std::string at = " (agents[" + std::to_string(i) + "].";
    if (Validity v = checker.check(a.start); v != Validity::kValid) {
      return invalid("invalid_start",
                     std::string("start is invalid: ") + to_string(v) + at + "start)", a.id);
    }
    if (Validity v = checker.check(a.goal); v == Validity::kObstacle) {
      // A well-formed request that simply cannot be achieved.
      return invalid("goal_in_collision", "goal collides with an obstacle" + at + "goal)", a.id);
    } else if (v != Validity::kValid) {
      return invalid("invalid_goal", std::string("goal is invalid: ") + to_string(v) + at + "goal)",
                     a.id);
    }
    robots.push_back(robot);
  }
  for (size_t i = 0; i < sc.agents.size(); ++i) {
    for (size_t j = i + 1; j < sc.agents.size(); ++j) {
      if (sc.agents[i].id == sc.agents[j].id)
        return invalid("duplicate_agent", "agent id used twice", sc.agents[i].id);
      if (robots_collide(*robots[i], sc.agents[i].start, *robots[j], sc.agents[j].start)) {
        return invalid("start_collision",
                       "starts of '" + sc.agents[i].id + "' and '" + sc.agents[j].id + "' overlap",
                       sc.agents[i].id);
      }
      if (robots_collide(*robots[i], sc.agents[i].goal, *robots[j], sc.agents[j].goal)) {
        return invalid("goal_collision",
                       "goals of '" + sc.agents[i].id + "' and '" + sc.agents[j].id + "' overlap",
                       sc.agents[i].id);
      }
    }
  }
  return std::nullopt;
}

RoadmapSet::RoadmapSet(const Workspace& workspace)
    : world_(std::make_shared<const CollisionWorld>(workspace)) {}

RoadmapSet::RoadmapSet(std::shared_ptr<const CollisionWorld> world) : world_(std::move(world)) {}

Prm& RoadmapSet::get(const std::string& key, const std::shared_ptr<const MountedRobot>& robot,
                     const PlannerOptions& options) {
  auto it = roadmaps_.find(key);
  if (it != roadmaps_.end()) return *it->second;
  auto checker = std::make_shared<const ValidityChecker>(world_, robot);
  auto motion = std::make_shared<const MotionValidator>(
      checker, default_motion_resolution(robot->model(), *world_));
  if (loader_) {
    if (std::unique_ptr<Prm> stored = loader_(key, robot, options, motion)) {
      Prm& ref = *stored;
      roadmaps_.emplace(key, std::move(stored));
      return ref;
    }
  }
  PrmOptions po;
  po.time_step = options.time_step;
  po.neighbors = options.neighbors;
  // Each roadmap draws its own sample sequence, derived from the seed of the
  // request that created it and its key (FNV-1a: the same on every platform).
  const uint64_t h = fnv1a(kFnvBasis, key.data(), key.size());
  po.seed = options.seed * 1000003ULL + h;
  auto prm = std::make_unique<Prm>(motion, po);
  Prm& ref = *prm;
  roadmaps_.emplace(key, std::move(prm));
  return ref;
}

void RoadmapSet::put(const std::string& key, std::unique_ptr<Prm> prm) {
  roadmaps_[key] = std::move(prm);
}

long RoadmapSet::total_vertices() const {
  long n = 0;
  for (const auto& [key, prm] : roadmaps_) n += prm->roadmap().num_vertices();
  return n;
}

Team::Team(const Scenario& scenario, RoadmapSet* roadmaps,
           std::shared_ptr<const CollisionWorld> world)
    : scenario_(scenario) {
  if (!roadmaps) {
    own_roadmaps_ = world ? std::make_unique<RoadmapSet>(std::move(world))
                          : std::make_unique<RoadmapSet>(scenario.workspace);
    roadmaps = own_roadmaps_.get();
  }
  roadmaps_ = roadmaps;
  for (const Agent& a : scenario_.agents) {
    auto robot = std::make_shared<const MountedRobot>(scenario_.robot_models.at(a.model), a.base);
    TeamAgent ta;
    ta.agent = &a;
    ta.robot = robot;
    ta.prm = &roadmaps_->get(roadmap_key(a, robot->model(), scenario_.planner.time_step), robot,
                             scenario_.planner);
    // A request's own setting: a shared roadmap may have been grown either way.
    ta.prm->set_lazy_edges(scenario_.planner.lazy_edges);
    agents_.push_back(ta);
  }
}

void Team::report_progress(const Termination& stop) const {
  if (Progress* p = stop.progress()) {
    long n = 0;
    std::vector<const Prm*> seen;
    for (const TeamAgent& ta : agents_) {
      if (std::find(seen.begin(), seen.end(), ta.prm) != seen.end()) continue;
      seen.push_back(ta.prm);
      n += ta.prm->roadmap().num_vertices();
    }
    p->roadmap_vertices.store(n, std::memory_order_relaxed);
  }
}

namespace {

// Runs grow on each roadmap, up to `threads` at a time (strided, so the
// split does not depend on timing). Distinct roadmaps share only what is
// thread-safe: the collision world and the validity checkers.
void grow_each(const std::vector<Prm*>& prms, int threads, int samples, const StopFn& stop) {
  const size_t n = std::min(prms.size(), static_cast<size_t>(std::max(threads, 1)));
  if (n <= 1) {
    for (Prm* prm : prms) prm->grow(samples, stop);
    return;
  }
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(n);
  for (size_t w = 0; w < n; ++w) {
    workers.emplace_back([&, w] {
      try {
        for (size_t k = w; k < prms.size(); k += n) prms[k]->grow(samples, stop);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  }
  for (std::thread& t : workers) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

// The roadmaps of these agents, each once (agents may share one), in order.
std::vector<Prm*> distinct_roadmaps(const std::vector<TeamAgent>& team,
                                    const std::vector<size_t>& agents) {
  std::vector<Prm*> prms;
  for (size_t i : agents) {
    if (std::find(prms.begin(), prms.end(), team[i].prm) == prms.end()) prms.push_back(team[i].prm);
  }
  return prms;
}

}  // namespace

std::optional<PlanError> Team::prepare(const Termination& stop, int connect_rounds) {
  const StopFn fn = stop.fn();
  std::vector<size_t> unbuilt;
  for (size_t i = 0; i < agents_.size(); ++i) {
    if (agents_[i].prm->roadmap().num_vertices() == 0) unbuilt.push_back(i);
  }
  const std::vector<Prm*> empty = distinct_roadmaps(agents_, unbuilt);
  grow_each(empty, scenario_.planner.threads, scenario_.planner.roadmap_samples, fn);
  for (Prm* prm : empty) roadmaps_->grew(*prm);
  for (TeamAgent& ta : agents_) {
    ta.start = ta.prm->connect(ta.agent->start).value_or(-1);
    ta.goal = ta.prm->connect(ta.agent->goal).value_or(-1);
    if (ta.start < 0 || ta.goal < 0) {
      return invalid("internal_error", "start or goal rejected by the roadmap", ta.agent->id);
    }
  }
  for (size_t i = 0; i < agents_.size(); ++i) {
    TeamAgent& ta = agents_[i];
    for (int round = 0; !ta.prm->connected(ta.start, ta.goal); ++round) {
      if (stop.stop())
        return invalid(to_string(stop.stop_status()), "stopped while connecting roadmaps",
                       ta.agent->id);
      if (round == connect_rounds) {
        return invalid("infeasible",
                       "start and goal are in different roadmap components after " +
                           std::to_string(ta.prm->samples_drawn()) + " samples",
                       ta.agent->id);
      }
      if (!grow(i, stop)) {
        PlanError e = resource_limit_error();
        e.agent = ta.agent->id;
        return e;
      }
    }
  }
  report_progress(stop);
  return std::nullopt;
}

bool Team::grow(size_t i, const Termination& stop) {
  return grow_agents({i}, stop);
}

PlanError Team::resource_limit_error() const {
  return invalid("resource_limit", "a roadmap reached the daemon's limit of " +
                                       std::to_string(max_roadmap_vertices_) +
                                       " vertices and may grow no more");
}

bool Team::grow_agents(const std::vector<size_t>& agents, const Termination& stop) {
  std::vector<Prm*> prms = distinct_roadmaps(agents_, agents);
  const size_t asked = prms.size();
  prms.erase(std::remove_if(prms.begin(), prms.end(),
                            [&](const Prm* prm) {
                              return prm->roadmap().num_vertices() >= max_roadmap_vertices_;
                            }),
             prms.end());
  if (prms.empty() && asked > 0) return false;
  grow_each(prms, scenario_.planner.threads, scenario_.planner.growth_samples, stop.fn());
  for (Prm* prm : prms) {
    roadmaps_->grew(*prm);
    if (Progress* p = stop.progress()) p->roadmap_growths.fetch_add(1, std::memory_order_relaxed);
  }
  report_progress(stop);
  return true;
}

std::map<std::string, long> Team::roadmap_sizes() const {
  std::map<std::string, long> sizes;
  for (const TeamAgent& ta : agents_) sizes[ta.agent->id] = ta.prm->roadmap().num_vertices();
  return sizes;
}

namespace {

bool boxes_overlap(const Aabb& a, const Aabb& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

}  // namespace

std::shared_ptr<const TimedObstacles::Track> TimedObstacles::track(
    std::shared_ptr<const MountedRobot> robot, std::vector<Config> samples) {
  auto t = std::make_shared<Track>();
  t->robot = std::move(robot);
  t->samples = std::move(samples);
  t->placed.resize(t->samples.size());
  t->boxes.reserve(t->samples.size());
  for (size_t k = 0; k < t->samples.size(); ++k) {
    t->placed[k].robot = t->robot.get();
    t->boxes.push_back(robot_aabb(*t->robot, t->samples[k], &t->placed[k].transforms));
  }
  return t;
}

void TimedObstacles::add(std::shared_ptr<const MountedRobot> robot, std::vector<Config> samples) {
  add(track(std::move(robot), std::move(samples)));
}

void TimedObstacles::add(std::shared_ptr<const Track> track) {
  tracks_.push_back(std::move(track));
}

bool TimedObstacles::collides(const MountedRobot& robot, const Config& q, long k) const {
  thread_local PlacedRobot me;
  me.robot = &robot;
  const Aabb box = robot_aabb(robot, q, &me.transforms);
  return collides(me, box, k);
}

bool TimedObstacles::collides(const PlacedRobot& me, const Aabb& box, long k) const {
  for (const auto& t : tracks_) {
    const size_t idx = std::min(static_cast<size_t>(k), t->samples.size() - 1);
    if (boxes_overlap(box, t->boxes[idx]) && robots_collide(me, t->placed[idx])) return true;
  }
  return false;
}

long TimedObstacles::last_collision(const MountedRobot& robot, const Config& q) const {
  PlacedRobot me;
  me.robot = &robot;
  const Aabb box = robot_aabb(robot, q, &me.transforms);
  long last = -1;
  for (const auto& t : tracks_) {
    for (long k = static_cast<long>(t->samples.size()) - 1; k > last; --k) {
      const auto idx = static_cast<size_t>(k);
      if (boxes_overlap(box, t->boxes[idx]) && robots_collide(me, t->placed[idx])) {
        last = k;
        break;
      }
    }
  }
  return last;
}

int TimedObstacles::rest_step(const MountedRobot& robot, const Config& q) const {
  const long last = last_collision(robot, q);
  return last < 0 ? 0 : static_cast<int>(last / substeps_) + 1;
}

long TimedObstacles::horizon() const {
  long h = 0;
  for (const auto& t : tracks_) h = std::max(h, static_cast<long>(t->samples.size()) - 1);
  return h;
}

std::vector<Config> sample_path(const Prm& prm, const std::vector<TimedState>& path, int substeps) {
  const Roadmap& rm = prm.roadmap();
  std::vector<Config> out;
  out.push_back(rm.vertex(path.front().vertex));
  for (size_t i = 1; i < path.size(); ++i) {
    const Config& a = rm.vertex(path[i - 1].vertex);
    const Config& b = rm.vertex(path[i].vertex);
    const long n = static_cast<long>(path[i].step - path[i - 1].step) * substeps;
    for (long k = 1; k <= n; ++k) {
      out.push_back(prm.model().interpolate(a, b, static_cast<double>(k) / static_cast<double>(n)));
    }
  }
  return out;
}

namespace {

// With `whole_steps`, the moving robots are checked at whole steps only.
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
  // and placing the robot (forward kinematics and bounds) was most of CBS-MP's
  // improvement phase on arms. Past kPlacements in all, motions are placed
  // each time instead.
  constexpr size_t kPlacements = size_t{1} << 18;
  const size_t shapes = robot.model().shapes().size();
  // Kept per thread (up to kRetained placements) for the next search: memory
  // fresh from the system faulted in page by page was a tenth of Scenario II's
  // time with four arms.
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
    // passing one another), so they fail sooner (Scenario II, 4 arms: 24
    // sub-steps checked per failing motion, in order).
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

std::vector<int> walk_of(const std::vector<TimedState>& path) {
  std::vector<int> walk;
  walk.reserve(path.size());
  for (const TimedState& s : path) walk.push_back(s.vertex);
  return walk;
}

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

AgentPath to_agent_path(const std::string& id, const Prm& prm, const std::vector<TimedState>& path,
                        double time_step) {
  AgentPath ap;
  ap.id = id;
  for (const TimedState& s : path)
    ap.waypoints.push_back({s.step * time_step, prm.roadmap().vertex(s.vertex)});
  return ap;
}

}  // namespace mrmp
