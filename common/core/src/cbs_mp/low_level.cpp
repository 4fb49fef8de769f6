// The low level: one agent's earliest-arriving timed roadmap walk that obeys
// its constraints (a space-time A*, or a focal search that breaks ties by
// conflicts with the other agents' current paths).
#include "environment.h"
#include "mrmp/core/input_checks.h"
#include "mrmp/core/space_time_search.h"
#include "tie_breaking.h"

namespace mrmp::cbs_mp_detail {

namespace {

using Constraint = RoadmapEnvironment::Constraint;

// One call's constraints, by how the low level meets them.
struct SortedConstraints {
  std::vector<const Constraint*> at_substep;  // kAvoid, kTouch, kNotAt, by sub-step
  std::vector<const Constraint*> from;        // kAvoidFrom
  int arrive_after = 0;                       // from kArriveAfter: the earliest arrival step
};

SortedConstraints sort_constraints(const std::vector<Constraint>& constraints) {
  SortedConstraints out;
  for (const Constraint& c : constraints) {
    if (c.kind == Constraint::Kind::kAvoidFrom) {
      out.from.push_back(&c);
    } else if (c.kind == Constraint::Kind::kArriveAfter) {
      out.arrive_after = std::max(out.arrive_after, static_cast<int>(c.substep / kSubsteps) + 1);
    } else {
      out.at_substep.push_back(&c);
    }
  }
  std::sort(out.at_substep.begin(), out.at_substep.end(),
            [](const Constraint* a, const Constraint* b) { return a->substep < b->substep; });
  return out;
}

// Whether `robot` at `mine` breaks c.
bool violates(const MountedRobot& robot, const Constraint& c, const Config& mine) {
  switch (c.kind) {
    case Constraint::Kind::kAvoid:
    case Constraint::Kind::kAvoidFrom:
      return robots_collide(robot, mine, *c.placed);
    case Constraint::Kind::kArriveAfter:
      return false;
    case Constraint::Kind::kTouch:
      return !robots_collide(robot, mine, *c.placed);
    case Constraint::Kind::kNotAt:
      return robot.model().difference(mine, c.q).cwiseAbs().maxCoeff() < 1e-9;
  }
  return false;
}

// The last sub-step of a constraint that resting at the goal breaks, or -1.
long last_goal_violation(const MountedRobot& robot, const std::vector<const Constraint*>& cs,
                         const Config& goal) {
  long last = -1;
  for (const Constraint* c : cs) {
    if (c->substep > last && violates(robot, *c, goal)) last = c->substep;
  }
  return last;
}

// When the agent may come to rest at its goal, and the search's horizon.
void bound_query(const SortedConstraints& sorted, long last_goal_violation, const StepsToGoal& h,
                 SpaceTimeQuery* q) {
  const std::vector<const Constraint*>& cs = sorted.at_substep;
  const long last_constraint = cs.empty() ? 0 : cs.back()->substep;
  q->goal_hold_from =
      std::max(sorted.arrive_after,
               last_goal_violation < 0 ? 0 : static_cast<int>(last_goal_violation / kSubsteps) + 1);
  long last_from = 0;
  for (const Constraint* c : sorted.from) last_from = std::max(last_from, c->substep);
  const int last_constraint_step =
      static_cast<int>(std::max(last_constraint, last_from) / kSubsteps) + 1;
  // After the last constraint an agent can take its shortest way home, so no
  // earliest arrival lies beyond this horizon. kAvoidFrom constraints hold
  // on after it, and may make that way longer: they get twice the slack. (A
  // walk longer still is not found; the focal search phase that makes these
  // constraints is not complete anyway, see first_conflict.)
  // Never past kMaxPlanSteps (input_checks.h): the plan's discretization cap.
  q->max_step = static_cast<int>(
      std::min<long>(kMaxPlanSteps, std::max<long>(q->goal_hold_from, last_constraint_step) +
                                        (sorted.from.empty() ? 1L : 2L) * h.max_steps + 1));
}

}  // namespace

// Whether the agent's motion u -> v, leaving at step t0_step and taking
// `steps`, obeys the call's constraints (the search's motion_ok).
class RoadmapEnvironment::MotionCheck {
 public:
  MotionCheck(RoadmapEnvironment& env, size_t agent, const std::vector<const Constraint*>& cs,
              const std::vector<const Constraint*>& from_cs)
      : env_(env),
        agent_(agent),
        rm_(env.team_.agents()[agent].prm->roadmap()),
        robot_(*env.team_.agents()[agent].robot),
        model_(robot_.model()),
        loose_box_(model_.kind() != RobotKind::kHolonomic2d),
        cs_(cs),
        from_cs_(from_cs),
        placed_mine_{&robot_, {}} {}

  bool operator()(int u, int v, int t0_step, int steps) {
    if (cs_.empty() && from_cs_.empty()) return true;
    u_ = u;
    v_ = v;
    t0_step_ = t0_step;
    k0_ = static_cast<long>(t0_step) * kSubsteps;
    k1_ = k0_ + static_cast<long>(steps) * kSubsteps;
    swept_.reset();
    grow_ = 0.0;
    placed_at_ = -1;
    for (const Constraint* c : from_cs_) {
      if (breaks_from(*c)) return false;
    }
    auto it = std::lower_bound(cs_.begin(), cs_.end(), k0_,
                               [](const Constraint* c, long k) { return c->substep < k; });
    for (; it != cs_.end() && (*it)->substep <= k1_; ++it) {
      if (breaks_at(**it)) return false;
    }
    return true;
  }

 private:
  // The robot's bounds along the motion: its box at u grown by the most
  // any of its points moves (a filter: never tighter than the robot); for
  // a robot whose box is loose, also its shapes' bounding spheres at u,
  // grown alike. False: it cannot touch the constraint's robot.
  bool may_touch(const Constraint& c) {
    if (!swept_) {
      swept_ = env_.vertex_boxes(agent_)[static_cast<size_t>(u_)];
      grow_ =
          (u_ == v_ ? 0.0 : model_.max_displacement(rm_.vertex(u_), rm_.vertex(v_))) + kBoxMargin;
      swept_->min.array() -= grow_;
      swept_->max.array() += grow_;
    }
    return overlap(*swept_, c.box) &&
           (!loose_box_ || spheres_near(env_.vertex_placed(agent_, u_), *c.placed, grow_));
  }

  Config config_at(long k) const {
    const double s = static_cast<double>(k - k0_) / static_cast<double>(k1_ - k0_);
    return u_ == v_ ? rm_.vertex(u_) : model_.interpolate(rm_.vertex(u_), rm_.vertex(v_), s);
  }

  // The robot is placed once per sub-step, for every constraint there.
  bool touches_at(long k, const Constraint& c) {
    if (placed_at_ != k) {
      robot_.transforms(config_at(k), &placed_mine_.transforms);
      placed_at_ = k;
    }
    return robots_collide(placed_mine_, *c.placed);
  }

  void remember(const Constraint& c, uint64_t key, bool broken) {
    if (c.verdicts->size() < kVerdicts && env_.verdict_entries_ < kVerdictBudget) {
      c.verdicts->emplace(key, broken);
      ++env_.verdict_entries_;
    }
  }

  // kAvoidFrom: every sub-step of the motion from the constraint's on,
  // against the other robot standing still. A motion wholly after it has
  // the same verdict at any departure, kept per edge.
  bool breaks_from(const Constraint& c) {
    const long from = std::max(k0_, c.substep);
    if (from > k1_ || !may_touch(c)) return false;
    const bool whole = from == k0_ && u_ < (1 << 24) && v_ < (1 << 24);
    const uint64_t key = (static_cast<uint64_t>(u_) << 40) | (static_cast<uint64_t>(v_) << 16);
    if (whole && c.verdicts) {
      auto found = c.verdicts->find(key);
      if (found != c.verdicts->end()) return found->second;
    }
    bool broken = false;
    for (long k = from; k <= k1_ && !broken; ++k) broken = touches_at(k, c);
    if (whole) {
      if (!c.verdicts) c.verdicts = std::make_shared<std::unordered_map<uint64_t, bool>>();
      remember(c, key, broken);
    }
    return broken;
  }

  // A constraint at one sub-step of the motion.
  bool breaks_at(const Constraint& c) {
    if (c.kind != Constraint::Kind::kNotAt && !may_touch(c)) {
      return c.kind != Constraint::Kind::kAvoid;  // cannot touch it: kTouch broken, kAvoid kept
    }
    if (c.kind == Constraint::Kind::kNotAt || u_ >= (1 << 24) || v_ >= (1 << 24) ||
        t0_step_ >= (1 << 16)) {
      return check(c);
    }
    if (!c.verdicts) c.verdicts = std::make_shared<std::unordered_map<uint64_t, bool>>();
    const uint64_t key = (static_cast<uint64_t>(u_) << 40) | (static_cast<uint64_t>(v_) << 16) |
                         static_cast<uint64_t>(t0_step_);
    auto found = c.verdicts->find(key);
    if (found != c.verdicts->end()) return found->second;
    const bool broken = check(c);
    remember(c, key, broken);
    return broken;
  }

  bool check(const Constraint& c) {
    if (c.kind == Constraint::Kind::kNotAt) return violates(robot_, c, config_at(c.substep));
    const bool touching = touches_at(c.substep, c);
    return c.kind == Constraint::Kind::kAvoid ? touching : !touching;
  }

  RoadmapEnvironment& env_;
  size_t agent_;
  const Roadmap& rm_;
  const MountedRobot& robot_;
  const RobotModel& model_;
  bool loose_box_;
  const std::vector<const Constraint*>& cs_;
  const std::vector<const Constraint*>& from_cs_;
  PlacedRobot placed_mine_;
  // The motion being checked.
  int u_ = 0, v_ = 0, t0_step_ = 0;
  long k0_ = 0, k1_ = 0;
  std::optional<Aabb> swept_;
  double grow_ = 0.0;
  long placed_at_ = -1;  // the sub-step `placed_mine_` is placed at
};

bool RoadmapEnvironment::low_level_once(size_t agent, const std::vector<Constraint>& constraints_in,
                                        const std::vector<Path>& current, Path* path,
                                        CbsMpStats& ls) {
  const auto t0 = Clock::now();
  const TeamAgent& ta = team_.agents()[agent];
  const Roadmap& rm = ta.prm->roadmap();
  const auto h = ta.prm->steps_to(ta.goal);
  const SortedConstraints sorted = sort_constraints(constraints_in);
  const std::vector<const Constraint*>& cs = sorted.at_substep;
  const MountedRobot& robot = *ta.robot;
  auto no_path = [&] {
    ls.low_level_s += seconds_since(t0);
    ++ls.low_level_calls;
    return false;
  };
  // Resting at the goal from arrival on must obey every later constraint.
  const Config& goal = rm.vertex(ta.goal);
  const long goal_violation = last_goal_violation(robot, cs, goal);
  // Resting at the goal lasts for ever, and so does a kAvoidFrom constraint.
  for (const Constraint* c : sorted.from) {
    if (violates(robot, *c, goal)) return no_path();
  }
  std::vector<Transform> tf;
  SpaceTimeQuery q;
  q.roadmap = &rm;
  q.start = ta.start;
  q.goal = ta.goal;
  q.heuristic = &h->steps;
  q.allow_wait = team_.options().allow_wait;
  bound_query(sorted, goal_violation, *h, &q);
  q.stop = [this] { return stop_.stop() || abandon_.load(std::memory_order_relaxed); };
  q.suboptimality = suboptimality_;
  // A state that cannot reach a kTouch constraint's traversals in time is pruned.
  TouchWindows touch;
  if (!touch_windows(ta, cs, q.allow_wait, &tf, &touch)) return no_path();
  if (!touch.empty()) {
    q.state_ok = [&touch](int v, int step) { return touch.reachable(v, step); };
  }
  MotionCheck motion(*this, agent, cs, sorted.from);
  q.motion_ok = [&motion](int u, int v, int t0_step, int steps) {
    return motion(u, v, t0_step, steps);
  };
  ConflictCounter conflicts(*this, agent, current);
  q.conflicts = [&conflicts](int u, int v, int t0_step, int steps) {
    return conflicts(u, v, t0_step, steps);
  };
  const SpaceTimeResult r = space_time_astar(q);
  if (!touch.empty()) {
    ls.touch_calls++;
    ls.touch_expansions += r.expansions;
    ls.touch_found += r.found ? 1 : 0;
  }
  ls.low_level_expansions += r.expansions;
  ++ls.low_level_calls;
  if (r.found) path->data = path_data(ta, r, &tf);
  ls.low_level_s += seconds_since(t0);
  return r.found;
}

}  // namespace mrmp::cbs_mp_detail
