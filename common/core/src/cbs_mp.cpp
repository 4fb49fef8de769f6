#include "mrmp/core/cbs_mp.h"

#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <queue>
#include <set>
#include <thread>
#include <unordered_map>

#include "mrmp/core/cbs.h"
#include "mrmp/core/conflict_detection.h"
#include "mrmp/core/input_checks.h"
#include "mrmp/core/portfolio.h"
#include "mrmp/core/space_time_search.h"

namespace mrmp {

namespace {

constexpr int kSubsteps = 10;
constexpr size_t kChunk = 8;  // steps per chunk box of a path (see PathData)

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Boxes are filters in front of the narrow phase: pairs less than this apart
// are always narrow-phase checked (well above FCL's tolerance).
constexpr double kBoxMargin = 1e-4;

bool overlap(const Aabb& a, const Aabb& b) {
  return (a.min.array() <= b.max.array() + kBoxMargin).all() &&
         (b.min.array() <= a.max.array() + kBoxMargin).all();
}

const Config& at(const std::vector<Config>& samples, long k) {
  return samples[std::min(static_cast<size_t>(k), samples.size() - 1)];
}

// The CBS environment on per-agent roadmaps (see cbs.h for the contract).
class RoadmapEnvironment {
 public:
  struct PathData {
    std::vector<TimedState> states;
    std::vector<Config> samples;   // at every sub-step up to the arrival
    std::vector<Aabb> step_boxes;  // the robot's bounds at every whole step, for tie-breaking
    Aabb bounds{Vec3::Zero(), Vec3::Zero()};  // the union of step_boxes
    // chunk_boxes[c]: the union of step_boxes[kChunk c .. kChunk (c + 1)], a
    // filter in front of them (the last one also holds the rest at the goal)
    std::vector<Aabb> chunk_boxes;
    // The robot placed at every whole step, when the focal low level counts
    // conflicts exactly (see exact_counts_); else empty.
    std::vector<PlacedRobot> step_placed;
    long lower_bound = 0;  // no path obeying the same constraints arrives earlier
  };
  // Immutable once planned and shared: a conflict-tree node copies its
  // parent's paths, and a path's samples (ten configurations a step) would
  // otherwise be copied into every node of the tree.
  struct Path {
    std::shared_ptr<const PathData> data;
    const PathData* operator->() const { return data.get(); }
    bool planned() const { return data != nullptr; }
  };
  // A constraint on one agent at one sub-step k. kAvoid is the paper's: do
  // not touch the other robot at configuration q. kTouch and kNotAt make the
  // third child that keeps the split complete (see constraints_from_conflict).
  struct Constraint {
    // kAvoidFrom and kArriveAfter are the two children of a target conflict
    // (see first_conflict): avoid the other robot at q at every sub-step from
    // `substep` on; arrive (come to rest at the goal) after `substep`.
    enum class Kind { kAvoid, kTouch, kNotAt, kAvoidFrom, kArriveAfter };
    Kind kind = Kind::kAvoid;
    long substep = 0;
    Config q;  // the other robot's (kAvoid, kTouch) or this agent's own (kNotAt)
    const MountedRobot* robot = nullptr;        // the other robot (kAvoid, kTouch)
    Aabb box{Vec3::Zero(), Vec3::Zero()};       // the other robot's bounds at q (kAvoid, kTouch)
    std::shared_ptr<const PlacedRobot> placed;  // the other robot at q (kAvoid, kTouch)
    // kTouch: per vertex, the last step to leave it and still touch in time
    // (computed on first use, shared by the copies in descendant nodes).
    mutable std::shared_ptr<const std::vector<int>> latest;
    // kAvoid, kTouch: whether the agent's motions (u, v, departure) break it,
    // as found so far. The low level meets the same motions against the same
    // constraint in every descendant node, so the copies share what one found
    // (a cache of a fixed function: no answer changes, as a constraint lives
    // in one query's tree and the roadmaps, so the vertex ids in the keys,
    // stay fixed for the query; growth starts a new one). At most kVerdicts
    // per constraint and kVerdictBudget in all, so that the cache stays small
    // next to the tree's own memory budget.
    mutable std::shared_ptr<std::unordered_map<uint64_t, bool>> verdicts;
  };
  static constexpr size_t kVerdicts = 1 << 12;
  static constexpr size_t kVerdictBudget = size_t{1} << 21;  // about 100 MB
  struct Conflict {
    TeamConflict at;
    Config qi, qj;    // both agents at the conflict's sub-step
    long window = 0;  // first sub-step of the time step holding it
    // The two-way split's constraints: both agents at sub-steps wk (see first_conflict).
    std::vector<Config> wi, wj;
    std::vector<long> wk;
    // A target conflict: one agent (at.i if rester_is_i, else at.j) rests at
    // its goal from before the conflict on, and the other one runs into it.
    bool target = false;
    bool rester_is_i = false;
  };

  // `complete`: split conflicts three ways, so that no plan is lost (see
  // constraints_from_conflict); otherwise the paper's two children only.
  // `suboptimality` w > 1: the low level is a focal search (ECBS), returning
  // a path at most w times the cheapest, with fewer conflicts.
  RoadmapEnvironment(Team& team, const Termination& stop, CbsMpStats& stats, bool complete,
                     double suboptimality, int interval_steps, bool finish_discarded = false)
      : team_(team),
        stop_(stop),
        stats_(stats),
        complete_(complete),
        suboptimality_(suboptimality),
        interval_steps_(interval_steps),
        target_split_(!complete && interval_steps > 0),
        exact_counts_(suboptimality > 1.0 && any_loose_box(team)),
        detector_(robots(team)),
        boxes_(team.agents().size()),
        placed_(team.agents().size()),
        motion_placed_(team.agents().size()),
        removed_(team.agents().size()),
        finish_discarded_(finish_discarded) {}

  size_t num_agents() const { return team_.agents().size(); }
  bool stop() const { return stop_.stop(); }
  long path_cost(const Path& p) const { return p->states.back().step; }
  long path_lower_bound(const Path& p) const { return p->lower_bound; }
  size_t path_bytes(const Path& p) const {
    const size_t dim = p->samples.empty() ? 0 : static_cast<size_t>(p->samples.front().size());
    // Each sample is a heap block of its own (Eigen's VectorXd), with the allocator's overhead.
    return sizeof(PathData) + p->states.size() * sizeof(TimedState) +
           p->samples.size() * (sizeof(Config) + dim * sizeof(double) + 16) +
           p->step_boxes.size() * sizeof(Aabb) +
           p->step_placed.size() *
               (sizeof(PlacedRobot) +
                (p->step_placed.empty() ? 0 : p->step_placed.front().transforms.size()) *
                    sizeof(Transform));
  }

  // On a lazy roadmap, the walk found has its unchecked edges checked, and
  // the search runs again without those that fail (each failure removes an
  // edge, so this ends). The walk kept is the best on a roadmap that holds
  // every valid edge, so it is the best on the checked one too.
  //
  // Two calls may run at once for agents on different roadmaps (see
  // concurrent_low_level): a call touches its agent's roadmap and caches, the
  // shared budgets are atomic, and its counts are added under a lock.
  bool low_level(size_t agent, const std::vector<Constraint>& constraints,
                 const std::vector<Path>& current, Path* path) {
    const Path before = *path;
    Prm& prm = *team_.agents()[agent].prm;
    std::vector<RemovedEdge>& removed = removed_[agent];
    removed.clear();
    CbsMpStats ls;
    bool found = false;
    for (;;) {
      if (!low_level_once(agent, constraints, current, path, ls)) {
        *path = before;
        break;
      }
      if (prm.roadmap().num_unchecked_edges() == 0 ||
          prm.check_walk(walk_of((*path)->states), &removed)) {
        found = true;
        break;
      }
      ++ls.lazy_replans;
    }
    std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.low_level_s += ls.low_level_s;
    stats_.low_level_calls += ls.low_level_calls;
    stats_.low_level_expansions += ls.low_level_expansions;
    stats_.touch_calls += ls.touch_calls;
    stats_.touch_expansions += ls.touch_expansions;
    stats_.touch_found += ls.touch_found;
    stats_.lazy_replans += ls.lazy_replans;
    return found;
  }

  // See Cbs: agents with roadmaps of their own, when the request allows threads.
  bool concurrent_low_level(size_t a, size_t b) const {
    const auto& agents = team_.agents();
    return team_.options().threads > 1 && a != b && agents[a].prm != agents[b].prm;
  }
  void abandon_low_level(bool abandon) {
    abandon_.store(abandon && !finish_discarded_, std::memory_order_relaxed);
  }
  // The edges the call removed go back, so that later searches see the
  // roadmap they would have seen without it: the plan is the one-thread
  // plan on lazy roadmaps too. (Its checks that passed stay marked, which
  // saves work and changes no search.)
  void discard_low_level(size_t agent) {
    ++stats_.side_by_side_discarded;
    stats_.edges_restored += static_cast<long>(removed_[agent].size());
    team_.agents()[agent].prm->restore_edges(removed_[agent]);
    removed_[agent].clear();
  }

  bool low_level_once(size_t agent, const std::vector<Constraint>& constraints_in,
                      const std::vector<Path>& current, Path* path, CbsMpStats& ls) {
    const auto t0 = Clock::now();
    const TeamAgent& ta = team_.agents()[agent];
    const Roadmap& rm = ta.prm->roadmap();
    const auto h = ta.prm->steps_to(ta.goal);
    std::vector<const Constraint*> cs;
    std::vector<const Constraint*> from_cs;  // kAvoidFrom
    int arrive_after = 0;                    // from kArriveAfter: the earliest arrival step
    for (const Constraint& c : constraints_in) {
      if (c.kind == Constraint::Kind::kAvoidFrom) {
        from_cs.push_back(&c);
      } else if (c.kind == Constraint::Kind::kArriveAfter) {
        arrive_after = std::max(arrive_after, static_cast<int>(c.substep / kSubsteps) + 1);
      } else {
        cs.push_back(&c);
      }
    }
    std::sort(cs.begin(), cs.end(),
              [](const Constraint* a, const Constraint* b) { return a->substep < b->substep; });
    const MountedRobot& robot = *ta.robot;
    const RobotModel& model = robot.model();
    auto violates = [&](const Constraint& c, const Config& mine) {
      switch (c.kind) {
        case Constraint::Kind::kAvoid:
        case Constraint::Kind::kAvoidFrom:
          return robots_collide(robot, mine, *c.placed);
        case Constraint::Kind::kArriveAfter:
          return false;
        case Constraint::Kind::kTouch:
          return !robots_collide(robot, mine, *c.placed);
        case Constraint::Kind::kNotAt:
          return model.difference(mine, c.q).cwiseAbs().maxCoeff() < 1e-9;
      }
      return false;
    };
    // Resting at the goal from arrival on must obey every later constraint.
    long last_goal_violation = -1;
    const Config& goal = rm.vertex(ta.goal);
    for (const Constraint* c : cs) {
      if (c->substep > last_goal_violation && violates(*c, goal)) last_goal_violation = c->substep;
    }
    // Resting at the goal lasts for ever, and so does a kAvoidFrom constraint.
    for (const Constraint* c : from_cs) {
      if (violates(*c, goal)) {
        ls.low_level_s += seconds_since(t0);
        ++ls.low_level_calls;
        return false;
      }
    }
    const long last_constraint = cs.empty() ? 0 : cs.back()->substep;
    std::vector<Transform> tf;
    SpaceTimeQuery q;
    q.roadmap = &rm;
    q.start = ta.start;
    q.goal = ta.goal;
    q.heuristic = &h->steps;
    q.allow_wait = team_.options().allow_wait;
    q.goal_hold_from = std::max(
        arrive_after,
        last_goal_violation < 0 ? 0 : static_cast<int>(last_goal_violation / kSubsteps) + 1);
    long last_from = 0;
    for (const Constraint* c : from_cs) last_from = std::max(last_from, c->substep);
    const int last_constraint_step =
        static_cast<int>(std::max(last_constraint, last_from) / kSubsteps) + 1;
    // After the last constraint an agent can take its shortest way home, so no
    // earliest arrival lies beyond this horizon. kAvoidFrom constraints hold
    // on after it, and may make that way longer: they get twice the slack. (A
    // walk longer still is not found; the focal search phase that makes these
    // constraints is not complete anyway, see first_conflict.)
    // Never past kMaxPlanSteps (input_checks.h): the plan's discretization cap.
    q.max_step = static_cast<int>(
        std::min<long>(kMaxPlanSteps, std::max<long>(q.goal_hold_from, last_constraint_step) +
                                          (from_cs.empty() ? 1L : 2L) * h->max_steps + 1));
    q.stop = [this] { return stop_.stop() || abandon_.load(std::memory_order_relaxed); };
    q.suboptimality = suboptimality_;
    // A kTouch constraint pins the agent near another robot at one instant.
    // Find the roadmap traversals that are there then; none means no path,
    // and a state that cannot reach one of them in time is pruned.
    std::vector<const std::vector<int>*> latest;  // per kTouch constraint
    std::vector<long> touch_at;
    for (const Constraint* c : cs) {
      if (c->kind != Constraint::Kind::kTouch) continue;
      if (!c->latest) {
        c->latest = std::make_shared<const std::vector<int>>(
            latest_departure(rm, touch_departures(ta, *c, q.allow_wait, &tf)));
      }
      if (*std::max_element(c->latest->begin(), c->latest->end()) < 0) {
        ls.low_level_s += seconds_since(t0);
        ++ls.low_level_calls;
        return false;
      }
      latest.push_back(c->latest.get());
      touch_at.push_back(c->substep);
    }
    if (!latest.empty()) {
      q.state_ok = [&](int v, int step) {
        for (size_t i = 0; i < latest.size(); ++i) {
          if (static_cast<long>(step) * kSubsteps <= touch_at[i] &&
              step > (*latest[i])[static_cast<size_t>(v)])
            return false;
        }
        return true;
      };
    }
    const bool loose_box = model.kind() != RobotKind::kHolonomic2d;
    PlacedRobot placed_mine{&robot, {}};
    q.motion_ok = [&](int u, int v, int t0_step, int steps) {
      if (cs.empty() && from_cs.empty()) return true;
      const long k0 = static_cast<long>(t0_step) * kSubsteps;
      const long k1 = k0 + static_cast<long>(steps) * kSubsteps;
      // The robot's bounds along the motion: its box at u grown by the most
      // any of its points moves (a filter: never tighter than the robot); for
      // a robot whose box is loose, also its shapes' bounding spheres at u,
      // grown alike. False: it cannot touch the constraint's robot.
      std::optional<Aabb> swept;
      double grow = 0.0;
      auto may_touch = [&](const Constraint& c) {
        if (!swept) {
          swept = vertex_boxes(agent)[static_cast<size_t>(u)];
          grow = (u == v ? 0.0 : model.max_displacement(rm.vertex(u), rm.vertex(v))) + kBoxMargin;
          swept->min.array() -= grow;
          swept->max.array() += grow;
        }
        return overlap(*swept, c.box) &&
               (!loose_box || spheres_near(vertex_placed(agent, u), *c.placed, grow));
      };
      auto config_at = [&](long k) {
        const double s = static_cast<double>(k - k0) / static_cast<double>(k1 - k0);
        return u == v ? rm.vertex(u) : model.interpolate(rm.vertex(u), rm.vertex(v), s);
      };
      // The robot is placed once per sub-step, for every constraint there.
      long placed_at = -1;  // the sub-step `placed_mine` is placed at
      auto touches_at = [&](long k, const Constraint& c) {
        if (placed_at != k) {
          robot.transforms(config_at(k), &placed_mine.transforms);
          placed_at = k;
        }
        return robots_collide(placed_mine, *c.placed);
      };
      // kAvoidFrom: every sub-step of the motion from the constraint's on,
      // against the other robot standing still. A motion wholly after it has
      // the same verdict at any departure, kept per edge.
      for (const Constraint* cp : from_cs) {
        const Constraint& c = *cp;
        const long from = std::max(k0, c.substep);
        if (from > k1 || !may_touch(c)) continue;
        const bool whole = from == k0 && u < (1 << 24) && v < (1 << 24);
        const uint64_t key = (static_cast<uint64_t>(u) << 40) | (static_cast<uint64_t>(v) << 16);
        if (whole && c.verdicts) {
          auto found = c.verdicts->find(key);
          if (found != c.verdicts->end()) {
            if (found->second) return false;
            continue;
          }
        }
        bool broken = false;
        for (long k = from; k <= k1 && !broken; ++k) broken = touches_at(k, c);
        if (whole) {
          if (!c.verdicts) c.verdicts = std::make_shared<std::unordered_map<uint64_t, bool>>();
          if (c.verdicts->size() < kVerdicts && verdict_entries_ < kVerdictBudget) {
            c.verdicts->emplace(key, broken);
            ++verdict_entries_;
          }
        }
        if (broken) return false;
      }
      auto it = std::lower_bound(cs.begin(), cs.end(), k0,
                                 [](const Constraint* c, long k) { return c->substep < k; });
      for (; it != cs.end() && (*it)->substep <= k1; ++it) {
        const Constraint& c = **it;
        if (c.kind != Constraint::Kind::kNotAt && !may_touch(c)) {
          if (c.kind == Constraint::Kind::kAvoid) continue;  // cannot touch it
          return false;                                      // kTouch: cannot touch it
        }
        auto check = [&] {
          if (c.kind == Constraint::Kind::kNotAt) return violates(c, config_at(c.substep));
          const bool touching = touches_at(c.substep, c);
          return c.kind == Constraint::Kind::kAvoid ? touching : !touching;
        };
        if (c.kind == Constraint::Kind::kNotAt || u >= (1 << 24) || v >= (1 << 24) ||
            t0_step >= (1 << 16)) {
          if (check()) return false;
          continue;
        }
        if (!c.verdicts) c.verdicts = std::make_shared<std::unordered_map<uint64_t, bool>>();
        const uint64_t key = (static_cast<uint64_t>(u) << 40) | (static_cast<uint64_t>(v) << 16) |
                             static_cast<uint64_t>(t0_step);
        auto found = c.verdicts->find(key);
        bool broken;
        if (found != c.verdicts->end()) {
          broken = found->second;
        } else {
          broken = check();
          if (c.verdicts->size() < kVerdicts && verdict_entries_ < kVerdictBudget) {
            c.verdicts->emplace(key, broken);
            ++verdict_entries_;
          }
        }
        if (broken) return false;
      }
      return true;
    };
    // Tie-breaking: among equally short walks, prefer those whose robot bounds
    // overlap fewer other agents' bounds at whole steps.
    std::vector<const Path*> others;
    for (size_t a = 0; a < current.size(); ++a) {
      if (a != agent && current[a].planned()) others.push_back(&current[a]);
    }
    // An edge's box is the union of its end vertices' boxes: coarse, but this
    // only breaks ties.
    const std::vector<Aabb>& boxes = vertex_boxes(agent);
    std::vector<Aabb> mine;  // per step of the motion being counted
    const bool precise_conflicts = suboptimality_ > 1.0;
    // exact_counts_: the whole steps of the motion at which the robot touches
    // another (FCL), where the others' chunk boxes meet the motion's box grown
    // by the most any of its points moves.
    auto exact_conflicts = [&](int u, int v, int t0_step, int steps, Aabb box) {
      const Config& qu = rm.vertex(u);
      const Config& qv = rm.vertex(v);
      const double grow = (u == v ? 0.0 : model.max_displacement(qu, qv)) + kBoxMargin;
      box.min.array() -= grow;
      box.max.array() += grow;
      int n = 0;
      for (const Path* o : others) {
        if (!overlap(box, (*o)->bounds)) continue;
        const std::vector<Aabb>& chunks = (*o)->chunk_boxes;
        const std::vector<PlacedRobot>& at_step = (*o)->step_placed;
        for (int k = 1; k <= steps; ++k) {
          const size_t sk = static_cast<size_t>(t0_step + k);
          if (!overlap(box, chunks[std::min(sk / kChunk, chunks.size() - 1)])) continue;
          if (robots_may_touch(motion_placed(agent, u, v, k, steps),
                               at_step[std::min(sk, at_step.size() - 1)]))
            ++n;
        }
      }
      return n;
    };
    q.conflicts = [&](int u, int v, int t0_step, int steps) {
      if (others.empty()) return 0;
      Aabb box = boxes[static_cast<size_t>(u)];
      box.min = box.min.cwiseMin(boxes[static_cast<size_t>(v)].min);
      box.max = box.max.cwiseMax(boxes[static_cast<size_t>(v)].max);
      if (exact_counts_) return exact_conflicts(u, v, t0_step, steps, box);
      // With the focal low level, the robot's box at each whole step, as
      // the others' are (interpolated between the end vertices' boxes:
      // exact for a robot that only translates, and only a tie-break count
      // anyway); with exact A*, the motion's box (coarser, and the answers
      // stay the tested ones). Either lies inside `box`.
      mine.assign(static_cast<size_t>(steps) + 1, box);
      if (precise_conflicts) {
        const Aabb& bu = boxes[static_cast<size_t>(u)];
        const Aabb& bv = boxes[static_cast<size_t>(v)];
        for (int t = 1; t <= steps; ++t) {
          const double s = u == v ? 1.0 : static_cast<double>(t) / steps;
          mine[static_cast<size_t>(t)].min = (1.0 - s) * bu.min + s * bv.min;
          mine[static_cast<size_t>(t)].max = (1.0 - s) * bu.max + s * bv.max;
        }
      }
      int n = 0;
      for (const Path* o : others) {
        if (!overlap(box, (*o)->bounds)) continue;  // else no step box can overlap
        const std::vector<Aabb>& chunks = (*o)->chunk_boxes;
        const std::vector<Aabb>& steps_of = (*o)->step_boxes;
        // Steps are looked at only in chunks whose box meets `box`: the
        // others' step boxes lie in their chunk's, and `mine` in `box`.
        for (int t = 1; t <= steps;) {
          const size_t step = static_cast<size_t>(t0_step + t);
          const size_t c = std::min(step / kChunk, chunks.size() - 1);
          // The steps of this chunk within the motion (the last chunk also
          // stands for every step after the path's end).
          const int end = c + 1 == chunks.size()
                              ? steps
                              : std::min(steps, static_cast<int>((c + 1) * kChunk) - t0_step - 1);
          if (overlap(box, chunks[c])) {
            for (int k = t; k <= end; ++k) {
              const size_t sk = static_cast<size_t>(t0_step + k);
              const Aabb& ob = steps_of[std::min(sk, steps_of.size() - 1)];
              const Aabb& m = mine[static_cast<size_t>(k)];
              if ((m.min.array() <= ob.max.array()).all() &&
                  (ob.min.array() <= m.max.array()).all())
                ++n;
            }
          }
          t = end + 1;
        }
      }
      return n;
    };
    const SpaceTimeResult r = space_time_astar(q);
    if (!latest.empty()) {
      ls.touch_calls++;
      ls.touch_expansions += r.expansions;
      ls.touch_found += r.found ? 1 : 0;
    }
    ls.low_level_expansions += r.expansions;
    ++ls.low_level_calls;
    if (r.found) {
      auto d = std::make_shared<PathData>();
      d->states = r.path;
      d->lower_bound = r.lower_bound;
      d->samples = sample_path(*ta.prm, r.path, kSubsteps);
      for (size_t k = 0; k < d->samples.size(); k += kSubsteps) {
        d->step_boxes.push_back(robot_aabb(robot, d->samples[k], &tf));
        if (exact_counts_) d->step_placed.push_back(place(robot, d->samples[k]));
      }
      d->bounds = d->step_boxes.front();
      for (size_t t = 0; t < d->step_boxes.size(); ++t) {
        const Aabb& b = d->step_boxes[t];
        d->bounds.min = d->bounds.min.cwiseMin(b.min);
        d->bounds.max = d->bounds.max.cwiseMax(b.max);
        // Step kChunk (c + 1) belongs to chunks c and c + 1.
        for (size_t c = t == 0 ? 0 : (t - 1) / kChunk; c <= t / kChunk; ++c) {
          if (c == d->chunk_boxes.size()) {
            d->chunk_boxes.push_back(b);
          } else {
            Aabb& cb = d->chunk_boxes[c];
            cb.min = cb.min.cwiseMin(b.min);
            cb.max = cb.max.cwiseMax(b.max);
          }
        }
      }
      path->data = std::move(d);
    }
    ls.low_level_s += seconds_since(t0);
    return r.found;
  }

  // The earliest conflict. For the two-way split, also both agents'
  // configurations at every sub-step of the time step holding it or, in
  // focal mode, at the whole steps from it on while the two keep colliding
  // (up to planner.split_interval more) and at the conflict's sub-step: robots that
  // cross collide for several steps, and a constraint on one step only moves
  // the collision to the next, one tree level per step (Scenario I, N = 64:
  // 1 of 3 seeds solved within 60 s with one step, 3 of 3 with the
  // interval). Each child still excludes the
  // conflict found, so the search progresses, and focal mode's bound is the
  // agents' shortest arrivals alone, which no split affects. The interval
  // split is not complete (it drops plans where both robots deviate a little
  // within the interval), as the one-step split is not either: a tree that
  // runs out grows the roadmaps, and on fixed roadmaps the complete split
  // searches them (query_cbs_mp), so no request is wrongly found infeasible.
  std::optional<Conflict> first_conflict(const std::vector<Path>& paths, long* num_conflicts) {
    const auto t0 = Clock::now();
    std::vector<const std::vector<Config>*> samples;
    for (const Path& p : paths) samples.push_back(&p->samples);
    const auto c = detector_.first_conflict(samples, num_conflicts);
    stats_.conflict_detection_s += seconds_since(t0);
    if (!c) return std::nullopt;
    Conflict out{
        *c, at(paths[c->i]->samples, c->substep), at(paths[c->j]->samples, c->substep), 0, {}, {},
        {}};
    // A target conflict (as in MAPF's target reasoning): one robot already
    // rests at its goal and the other runs into it. The interval split would
    // only move the collision on by its interval, again and again, while the
    // moving robot's detours lengthen (Scenario II, N = 8: a chain of more
    // than ten nodes on one pair). Its split loses no plan: in any
    // conflict-free plan either the resting robot arrives after the
    // conflict's step, or it rests there from then on and the other avoids
    // it at its goal from the conflict on.
    // Only the focal search phase uses it; the exact search and the complete
    // split keep the paper's constraints.
    const auto rests = [&](size_t a) { return path_cost(paths[a]) * kSubsteps <= c->substep; };
    if (target_split_ && rests(c->i) != rests(c->j)) {
      out.target = true;
      out.rester_is_i = rests(c->i);
      return out;
    }
    if (!complete_) {
      out.window = (c->substep / kSubsteps) * kSubsteps;
      long end = out.window + kSubsteps;
      if (interval_steps_ > 0) {
        const std::vector<Config>& si = paths[c->i]->samples;
        const std::vector<Config>& sj = paths[c->j]->samples;
        const MountedRobot& ri = *team_.agents()[c->i].robot;
        const MountedRobot& rj = *team_.agents()[c->j].robot;
        const long last = static_cast<long>(std::max(si.size(), sj.size())) - 1;
        for (int s = 0; s < interval_steps_ && end < last; ++s) {
          bool hit = false;
          for (long k = end + 1; k <= end + kSubsteps && !hit; ++k) {
            hit = robots_collide(ri, at(si, k), rj, at(sj, k));
          }
          if (!hit) break;
          end += kSubsteps;
        }
      }
      // The one-step split holds every sub-step of the step; the interval's
      // its whole steps and the conflict's own sub-step, as every sub-step
      // of up to 11 steps would make each motion check meet hundreds of
      // constraints (four-arms, ECBS 1.5 / 1.5, seeds 1-3: 4.5 / 53 / 1.5 s
      // with every sub-step, 1.5 / 4.0 / 0.6 s with these).
      const long stride = interval_steps_ > 0 ? kSubsteps : 1;
      for (long k = out.window; k <= end; ++k) {
        if ((k - out.window) % stride != 0 && k != c->substep) continue;
        out.wk.push_back(k);
        out.wi.push_back(at(paths[c->i]->samples, k));
        out.wj.push_back(at(paths[c->j]->samples, k));
      }
    }
    return out;
  }

  std::pair<size_t, size_t> conflict_agents(const Conflict& c) const { return {c.at.i, c.at.j}; }

  // The same conflict with the interval split's interval halved (in whole
  // steps), then the conflict's own sub-step alone (the paper's constraint);
  // none past that, or for the complete split and the one-step split. Every
  // weaker split still holds the conflict's sub-step, so each child still
  // excludes the conflict found. An interval can leave an agent that may not
  // wait no first move at all (Scenario II: interlocked arms, where a
  // neighbour sweeping in for 11 steps left both children without a path,
  // and the roadmaps grew again and again around the same dead split).
  std::optional<Conflict> weaker_conflict(const Conflict& c) const {
    if (complete_ || interval_steps_ <= 0 || c.wk.size() <= 1) return std::nullopt;
    const long span = (c.wk.back() - c.window) / kSubsteps;  // whole steps past the window
    Conflict out = c;
    out.wk.clear();
    out.wi.clear();
    out.wj.clear();
    const long keep = span > 0 ? c.window + (span / 2) * kSubsteps : -1;
    for (size_t m = 0; m < c.wk.size(); ++m) {
      if (c.wk[m] <= keep || c.wk[m] == c.at.substep) {
        out.wk.push_back(c.wk[m]);
        out.wi.push_back(c.wi[m]);
        out.wj.push_back(c.wj[m]);
      }
    }
    return out;
  }

  // Agents i and j collide at sub-step k, at configurations p_i and p_j.
  // Complete split (the certificate phase). The paper's two children: i avoids p_j at k; j avoids
  // p_i at k. They miss the plans where, at k, i touches p_j and j touches p_i while the two are
  // apart, so a third child, planned only when the search reaches it, holds
  // exactly those: i touches p_j, j touches p_i, neither at its own p. Every
  // conflict-free plan lies in one of the three, so no optimum is lost.
  std::vector<CbsChild<Constraint>> constraints_from_conflict(const Conflict& c) const {
    using Kind = Constraint::Kind;
    const auto& agents = team_.agents();
    const MountedRobot* ri = agents[c.at.i].robot.get();
    const MountedRobot* rj = agents[c.at.j].robot.get();
    const long k = c.at.substep;
    std::vector<Transform> tf;
    auto about = [&tf](Kind kind, long at, const Config& q, const MountedRobot* r) {
      Constraint out{kind, at, q, r, Aabb{Vec3::Zero(), Vec3::Zero()}, nullptr, {}, {}};
      if (r) {
        out.box = robot_aabb(*r, q, &tf);
        out.placed = std::make_shared<const PlacedRobot>(place(*r, q));
      }
      return out;
    };
    if (c.target) {
      const size_t rester = c.rester_is_i ? c.at.i : c.at.j;
      const size_t mover = c.rester_is_i ? c.at.j : c.at.i;
      const Config& rest = c.rester_is_i ? c.qi : c.qj;
      ++stats_.target_splits;
      return {CbsChild<Constraint>{
                  {{mover, about(Kind::kAvoidFrom, k, rest, agents[rester].robot.get())}}, false},
              CbsChild<Constraint>{{{rester, about(Kind::kArriveAfter, k, rest, nullptr)}}, false}};
    }
    CbsChild<Constraint> avoid_i{{{c.at.i, about(Kind::kAvoid, k, c.qj, rj)}}, false};
    CbsChild<Constraint> avoid_j{{{c.at.j, about(Kind::kAvoid, k, c.qi, ri)}}, false};
    CbsChild<Constraint> both{{{c.at.i, about(Kind::kTouch, k, c.qj, rj)},
                               {c.at.i, about(Kind::kNotAt, k, c.qi, nullptr)},
                               {c.at.j, about(Kind::kTouch, k, c.qi, ri)},
                               {c.at.j, about(Kind::kNotAt, k, c.qj, nullptr)}},
                              true};
    if (complete_) return {avoid_i, avoid_j, both};
    // The search phase: each child avoids the other robot over the whole time
    // step holding the conflict, as the paper's step-level constraint does
    // (in focal mode, over the collision interval: see first_conflict);
    // stronger than one sub-step, so the tree stays small.
    CbsChild<Constraint> step_i, step_j;
    for (size_t m = 0; m < c.wi.size(); ++m) {
      const long km = c.wk[m];
      step_i.constraints.push_back({c.at.i, about(Kind::kAvoid, km, c.wj[m], rj)});
      step_j.constraints.push_back({c.at.j, about(Kind::kAvoid, km, c.wi[m], ri)});
    }
    return {step_i, step_j};
  }

 private:
  // The agent's bounds at every vertex of its roadmap, which stays fixed for
  // the whole query.
  const std::vector<Aabb>& vertex_boxes(size_t agent) {
    std::vector<Aabb>& b = boxes_[agent];
    const TeamAgent& ta = team_.agents()[agent];
    const Roadmap& rm = ta.prm->roadmap();
    std::vector<Transform> tf;
    while (static_cast<int>(b.size()) < rm.num_vertices()) {
      b.push_back(robot_aabb(*ta.robot, rm.vertex(static_cast<int>(b.size())), &tf));
    }
    return b;
  }

  // The agent placed at every vertex of its roadmap, on demand.
  const PlacedRobot& vertex_placed(size_t agent, int u) {
    std::vector<std::optional<PlacedRobot>>& p = placed_[agent];
    const TeamAgent& ta = team_.agents()[agent];
    p.resize(static_cast<size_t>(ta.prm->roadmap().num_vertices()));
    std::optional<PlacedRobot>& at = p[static_cast<size_t>(u)];
    if (!at) at = place(*ta.robot, ta.prm->roadmap().vertex(u));
    return *at;
  }

  // The agent placed at whole step k (1..steps) of its motion u -> v, on
  // demand and kept for the query (its roadmaps stay fixed until the query
  // ends, and growth starts a new one): the focal count meets the same motions at
  // many departure times and in many low-level calls (forward kinematics
  // was a third of Scenario II's low level). Past kPlacedBudget placements
  // in all, they are computed each time instead.
  const PlacedRobot& motion_placed(size_t agent, int u, int v, int k, int steps) {
    if (u == v) return vertex_placed(agent, u);
    const TeamAgent& ta = team_.agents()[agent];
    const Roadmap& rm = ta.prm->roadmap();
    auto make = [&] {
      return place(*ta.robot, ta.robot->model().interpolate(rm.vertex(u), rm.vertex(v),
                                                            static_cast<double>(k) / steps));
    };
    if (u >= (1 << 24) || v >= (1 << 24) || k >= (1 << 16) || placed_entries_ >= kPlacedBudget) {
      thread_local PlacedRobot scratch;
      scratch = make();
      return scratch;
    }
    const uint64_t key = (static_cast<uint64_t>(u) << 40) | (static_cast<uint64_t>(v) << 16) |
                         static_cast<uint64_t>(k);
    auto& cache = motion_placed_[agent];
    auto found = cache.find(key);
    if (found != cache.end()) return found->second;
    ++placed_entries_;
    return cache.emplace(key, make()).first->second;
  }

  // For a kTouch constraint at sub-step k: per vertex u, the latest step at
  // which the agent may leave u (along an edge, or by waiting or resting there)
  // and be touching the other robot at k; -1 where none.
  //
  // Only departures the agent can make count: it cannot be at u before
  // from_start[u], the fewest steps from its start to u, so departures at
  // t0 < from_start[u] are not tried (nor any u with from_start[u] > k / 10).
  // No answer of the low level changes: a state (v, t) it reaches has
  // t >= from_start[v], so a departure at u that a walk from (v, t) makes is
  // at t + steps(v, u) >= from_start[v] + steps(v, u) >= from_start[u], and
  // latest_departure keeps, at every reachable state, the departures that
  // count. Conflicts come early in a plan, so most of a large roadmap is skipped
  // (Scenario II, 2 arms: this function was 90% of the certificate's time).
  std::vector<int> touch_departures(const TeamAgent& ta, const Constraint& c, bool allow_wait,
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

  // latest[v] = max over u of (departure[u] - steps from v to u): the last
  // step at which leaving v can still make one of those departures.
  static std::vector<int> latest_departure(const Roadmap& rm, std::vector<int> latest) {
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

  static std::vector<std::shared_ptr<const MountedRobot>> robots(const Team& team) {
    std::vector<std::shared_ptr<const MountedRobot>> r;
    for (const TeamAgent& a : team.agents()) r.push_back(a.robot);
    return r;
  }

  static bool any_loose_box(const Team& team) {
    for (const TeamAgent& a : team.agents()) {
      if (a.robot->model().kind() != RobotKind::kHolonomic2d) return true;
    }
    return false;
  }

  Team& team_;
  const Termination& stop_;
  CbsMpStats& stats_;
  bool complete_;
  double suboptimality_;
  int interval_steps_;
  bool target_split_;  // split target conflicts their own way (see first_conflict)
  // The focal low level counts a conflict where the robots' boxes overlap at
  // a whole step: exact for robots that only translate (holonomic_2d), far
  // too coarse for an arm, whose box spans its reach. With any other robot in
  // the team, overlapping boxes are narrow-phase checked.
  bool exact_counts_;
  std::atomic<size_t> verdict_entries_{0};  // in every constraint's verdicts (see Constraint)
  std::atomic<bool> abandon_{false};        // see abandon_low_level
  std::mutex stats_mutex_;                  // see low_level
  ConflictDetector detector_;
  std::vector<std::vector<Aabb>> boxes_;
  std::vector<std::vector<std::optional<PlacedRobot>>> placed_;  // see vertex_placed
  // See motion_placed. A placement of a two-link arm is about 0.5 kB.
  static constexpr size_t kPlacedBudget = size_t{1} << 18;
  std::vector<std::unordered_map<uint64_t, PlacedRobot>> motion_placed_;
  std::atomic<size_t> placed_entries_{0};
  // Per agent, the edges its latest low-level call removed (see discard_low_level).
  std::vector<std::vector<RemovedEdge>> removed_;
  bool finish_discarded_;  // CbsMpQueryOptions::finish_discarded_children
};

}  // namespace

namespace {

// A portfolio member's work so far (see portfolio.h): its low-level
// expansions and its conflict-tree expansions, with `in_query` of the running
// query's; so the work a member does is counted in units that take about
// the same time in every member. Deterministic, as the members plan on one
// thread each.
long portfolio_work(const CbsMpStats& stats, long in_query) {
  return stats.low_level_expansions + stats.ct_expanded + in_query;
}

// `gated`: the search phase of a portfolio member waits at its gate.
CbsResult<RoadmapEnvironment::Path> run_query(Team& team, const Termination& stop,
                                              CbsMpStats& stats, bool complete, long limit,
                                              long cutoff, const CbsMpQueryOptions& q,
                                              double suboptimality, bool gated) {
  const CbsCost cost = team.options().objective == Objective::kSumOfCosts ? CbsCost::kSumOfCosts
                                                                          : CbsCost::kMakespan;
  // The low level's focal bound: up to the search's own (a complete split,
  // the certificate, runs with none).
  const double low_level =
      complete ? 1.0 : std::min(suboptimality, team.options().low_level_suboptimality);
  // Focal mode's two-way split constrains the pair's whole collision
  // interval (see first_conflict); the exact mode's search keeps the paper's
  // one step, and the complete split one sub-step.
  const int interval = !complete && suboptimality > 1.0 ? team.options().split_interval : 0;
  RoadmapEnvironment env(team, stop, stats, complete, low_level, interval,
                         q.finish_discarded_children);
  Cbs<RoadmapEnvironment> cbs(env, cost, limit, cutoff, suboptimality, q.max_tree_bytes);
  if (gated && q.portfolio) {
    cbs.set_expansion_gate([&q, &stop, &stats](long expanded) {
      return q.portfolio->proceed(q.member, portfolio_work(stats, expanded), stop.fn());
    });
  }
  auto r = cbs.search();
  stats.side_by_side += cbs.side_by_side();
  ++stats.queries;
  stats.ct_expanded += r.expanded;
  stats.ct_generated += r.generated;
  stats.weakened_splits += r.weakened;
  return r;
}

// The improvement phase of focal mode: the focal search's plan, made cheaper
// one agent at a time (as a large-neighbourhood search with neighbourhoods of
// one agent). Each round replans, in agent order, every agent that arrives
// later than its shortest walk alone, with the exact low level, against the
// other agents' current paths as moving obstacles at every sub-step (the
// instants at which plans are validated), and keeps the new walk when it
// arrives earlier. So every plan it keeps is conflict-free and no costlier
// than the one before. It ends after a round without a change, after
// `rounds` rounds, or at the deadline (keeping what it has).
void improve_plan(Team& team, const Termination& stop, int rounds,
                  std::vector<std::vector<TimedState>>& paths,
                  const std::vector<RoadmapEnvironment::Path>& planned, CbsMpStats& stats) {
  const auto t0 = Clock::now();
  const int sub = kSubsteps;
  const size_t n = paths.size();
  std::vector<std::shared_ptr<const TimedObstacles::Track>> tracks;
  for (size_t a = 0; a < n; ++a)
    tracks.push_back(TimedObstacles::track(team.agents()[a].robot, planned[a]->samples));
  for (int round = 0; round < rounds; ++round) {
    bool changed = false;
    for (size_t a = 0; a < n && !stop.stop(); ++a) {
      const TeamAgent& ta = team.agents()[a];
      const int arrival = paths[a].back().step;
      const int alone = ta.prm->steps_to(ta.goal)->steps[static_cast<size_t>(ta.start)];
      if (arrival <= alone) continue;
      TimedObstacles moving(sub);
      for (size_t b = 0; b < n; ++b) {
        if (b != a) moving.add(tracks[b]);
      }
      ++stats.improve_calls;
      const int hold = moving.rest_step(*ta.robot, ta.prm->roadmap().vertex(ta.goal));
      // Most replans find nothing earlier (Scenario II, 4 arms, 60 seeds: 169
      // of 182), and proving it checks every sub-step of every motion in
      // reach: the whole-step screen proved 128 of them for a fraction of that.
      if (!may_avoid(ta, moving, team.options().allow_wait, hold, arrival - 1, stop.fn())) {
        ++stats.improve_screened;
        continue;
      }
      SpaceTimeResult r =
          plan_avoiding(ta, moving, team.options().allow_wait, hold, arrival - 1, stop.fn());
      stats.low_level_expansions += r.expansions;
      if (!r.found || r.path.back().step >= arrival) continue;
      paths[a] = std::move(r.path);
      tracks[a] = TimedObstacles::track(ta.robot, sample_path(*ta.prm, paths[a], sub));
      ++stats.improved_paths;
      changed = true;
    }
    if (!changed || stop.stop()) break;
  }
  stats.improve_s += seconds_since(t0);
}

}  // namespace

// Two phases. The search: the paper's two-way split, with the size-limited
// tree and roadmap growth, finds a plan quickly. The certificate: on the
// final roadmaps, the complete three-way split looks for a strictly cheaper
// plan, within certify_limit nodes. If it finds one, that plan is returned; if
// it exhausts the tree, the plan is optimal and lower_bound equals cost;
// otherwise lower_bound is the smallest cost it left open, a true bound.
// In focal mode (suboptimality > 1) there is no certificate, and lower_bound
// is the sum (or largest) of the agents' shortest arrivals alone.
Plan query_cbs_mp(Team& team, const Termination& stop, bool grow, CbsMpStats* stats_out,
                  const CbsMpQueryOptions& query) {
  const size_t max_tree_bytes = query.max_tree_bytes;
  CbsMpStats local;
  CbsMpStats& stats = stats_out ? *stats_out : local;
  const PlannerOptions& o = team.options();
  Plan plan;
  plan.algorithm = Algorithm::kCbsMp;
  plan.objective = o.objective;
  plan.time_step = o.time_step;
  auto fill_stats = [&] {
    if (Progress* p = stop.progress()) {
      p->conflict_tree_nodes.store(stats.ct_expanded, std::memory_order_relaxed);
    }
    plan.stats.conflict_tree_nodes = stats.ct_expanded;
    plan.stats.roadmap_growths = stats.roadmap_growths;
    plan.stats.roadmap_vertices = team.roadmap_sizes();
  };
  auto stopped = [&] {
    plan.status = stop.stop_status();
    plan.error =
        PlanError{to_string(plan.status), "the deadline passed or the request was cancelled", ""};
    fill_stats();
    return plan;
  };
  auto out_of_memory = [&](long lower_bound) {
    plan.status = Status::kTimeout;
    plan.error =
        PlanError{"memory_limit",
                  "the conflict tree reached its memory limit of " +
                      std::to_string((max_tree_bytes + 1023) >> 10) + " KiB without a plan",
                  ""};
    plan.lower_bound = static_cast<double>(lower_bound) * o.time_step;
    fill_stats();
    return plan;
  };
  // The first query gets conflict_tree_limit nodes; each query after a growth
  // gets twice as many as the one before. Growth alone can make the tree
  // harder (a denser roadmap offers more near-identical alternatives to each
  // conflict), and a growing limit keeps the query complete on any roadmap.
  //
  // The doubling counts the growths the roadmaps already hold: a request on
  // roadmaps that earlier requests grew (in this process or before a restart)
  // starts at their level, rather than failing at the first limit and growing
  // them again, which would grow them on every repeat of the same request.
  int generation = 0;
  for (const TeamAgent& ta : team.agents()) {
    const uint64_t drawn = ta.prm->samples_drawn();
    const auto initial = static_cast<uint64_t>(o.roadmap_samples);
    const auto step = static_cast<uint64_t>(o.growth_samples);
    if (drawn > initial) {
      generation = std::max(generation, static_cast<int>((drawn - initial + step - 1) / step));
    }
  }
  long limit = std::min<long>(static_cast<long>(o.conflict_tree_limit) << std::min(generation, 20),
                              1L << 24);
  CbsResult<RoadmapEnvironment::Path> found;
  for (;; limit = std::min<long>(limit * 2, 1L << 24)) {
    found = run_query(team, stop, stats, false, limit, std::numeric_limits<long>::max(), query,
                      o.suboptimality, true);
    if (Progress* p = stop.progress()) {
      p->conflict_tree_nodes.store(stats.ct_expanded, std::memory_order_relaxed);
    }
    if (found.outcome == CbsOutcome::kSolved) break;
    if (found.outcome == CbsOutcome::kStopped || stop.stop()) return stopped();
    if (found.outcome == CbsOutcome::kMemoryLimit) return out_of_memory(found.lower_bound);
    if (!grow) {
      // Without growth the two-way split's failure proves nothing: let the
      // complete split search the same roadmaps.
      found = run_query(team, stop, stats, true, o.conflict_tree_limit,
                        std::numeric_limits<long>::max(), query, 1.0, true);
      if (found.outcome == CbsOutcome::kSolved) break;
      if (found.outcome == CbsOutcome::kStopped || stop.stop()) return stopped();
      if (found.outcome == CbsOutcome::kMemoryLimit) return out_of_memory(found.lower_bound);
      plan.status =
          found.outcome == CbsOutcome::kNoSolution ? Status::kInfeasible : Status::kTimeout;
      plan.error = PlanError{found.outcome == CbsOutcome::kNoSolution ? "no_solution_on_roadmaps"
                                                                      : "conflict_tree_limit",
                             "no conflict-free plan on the current roadmaps", ""};
      plan.lower_bound = static_cast<double>(found.lower_bound) * o.time_step;
      fill_stats();
      return plan;
    }
    // The tree overflowed (or had no solution on these roadmaps): grow the
    // roadmaps of the agents in conflict (all of them if none was) and query
    // again; a portfolio member only while its plan could still be the answer.
    if (query.portfolio &&
        !query.portfolio->proceed(query.member, portfolio_work(stats, 0), stop.fn()))
      return stopped();
    const auto g0 = Clock::now();
    std::vector<size_t> to_grow;
    for (size_t a = 0; a < team.agents().size(); ++a) {
      if (found.involved.empty() || found.involved.count(a)) to_grow.push_back(a);
    }
    if (!team.grow_agents(to_grow, stop)) {
      plan.status = Status::kTimeout;
      plan.error = team.resource_limit_error();
      plan.lower_bound = static_cast<double>(found.lower_bound) * o.time_step;
      fill_stats();
      return plan;
    }
    ++stats.roadmap_growths;
    stats.roadmap_growth_s += seconds_since(g0);
  }
  // A portfolio member's plan goes on only as the portfolio's answer.
  if (query.portfolio &&
      !query.portfolio->solved(query.member, portfolio_work(stats, 0), stop.fn()))
    return stopped();
  long lower_bound = found.cost;
  if (Progress* p = stop.progress()) {
    p->best_cost.store(static_cast<double>(found.cost) * o.time_step, std::memory_order_relaxed);
  }
  if (o.suboptimality > 1.0) {
    // Focal mode asks for a plan, not a proof: no certificate. The bound is
    // the one every plan on these roadmaps obeys, each agent's fewest steps
    // from start to goal (summed, or the largest). A certificate of the
    // complete split raises it little on crossings (Scenario I, N = 32: by
    // 0.01 % in 256 nodes) and would take most of the request's time.
    lower_bound = 0;
    for (const TeamAgent& ta : team.agents()) {
      const long alone = ta.prm->steps_to(ta.goal)->steps[static_cast<size_t>(ta.start)];
      lower_bound = add_to_team_cost(o.objective, lower_bound, alone);
    }
    lower_bound = std::min(lower_bound, found.cost);
  } else if (o.certify_limit > 0 && !stop.stop()) {
    auto better =
        run_query(team, stop, stats, true, o.certify_limit, found.cost, query, 1.0, false);
    if (better.outcome == CbsOutcome::kSolved) {
      found = std::move(better);
      lower_bound = found.cost;
    } else if (better.outcome != CbsOutcome::kNoSolution) {
      lower_bound = std::min(found.cost, better.lower_bound);
    }
  } else {
    lower_bound = 0;  // nothing certified
  }
  std::vector<std::vector<TimedState>> paths;
  for (const RoadmapEnvironment::Path& p : found.paths) paths.push_back(p->states);
  long cost = found.cost;
  if (o.suboptimality > 1.0 && o.improve_rounds > 0 && !stop.stop()) {
    improve_plan(team, stop, o.improve_rounds, paths, found.paths, stats);
    cost = 0;
    for (const std::vector<TimedState>& p : paths) {
      cost = add_to_team_cost<long>(o.objective, cost, p.back().step);
    }
    if (Progress* p = stop.progress()) {
      p->best_cost.store(static_cast<double>(cost) * o.time_step, std::memory_order_relaxed);
    }
  }
  plan.status = Status::kSolved;
  plan.cost = static_cast<double>(cost) * o.time_step;
  plan.lower_bound = static_cast<double>(std::min(lower_bound, cost)) * o.time_step;
  for (size_t a = 0; a < paths.size(); ++a) {
    const TeamAgent& ta = team.agents()[a];
    plan.agents.push_back(to_agent_path(ta.agent->id, *ta.prm, paths[a], o.time_step));
  }
  fill_stats();
  return plan;
}

uint64_t portfolio_seed(uint64_t seed, int member) {
  if (member == 0) return seed;
  // splitmix64 of the seed offset by the member: nearby seeds and members
  // give unrelated roadmaps.
  uint64_t z = seed + static_cast<uint64_t>(member) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {

// planner.portfolio > 1: the members of portfolio.h, member 0 on `team` (the
// request's roadmaps, prepared, planning on one thread) on this thread, the
// others on their own.
Plan query_portfolio(const Scenario& scenario, Team& team, const Termination& stop,
                     CbsMpStats* stats_out, const CbsMpQueryOptions& options) {
  const int members = scenario.planner.portfolio;
  PortfolioGate gate(members);
  // Members past 0: the request with its own seed (scenarios[0] is unused).
  std::vector<Scenario> scenarios(static_cast<size_t>(members), scenario);
  for (int m = 1; m < members; ++m) {
    PlannerOptions& o = scenarios[static_cast<size_t>(m)].planner;
    o.seed = portfolio_seed(scenario.planner.seed, m);
    o.threads = 1;  // so that each member's work counts are its own, run after run
    o.portfolio = 1;
  }
  std::vector<Plan> plans(static_cast<size_t>(members));
  std::vector<CbsMpStats> stats(static_cast<size_t>(members));
  std::vector<std::exception_ptr> errors(static_cast<size_t>(members));
  auto run = [&](int m) {
    const auto k = static_cast<size_t>(m);
    // Progress is member 0's until the answer is known.
    Termination own(stop, gate.abort_flag(m), m == 0 ? stop.progress() : nullptr);
    CbsMpQueryOptions q = options;
    q.portfolio = &gate;
    q.member = m;
    // The request's conflict-tree budget, shared equally.
    q.max_tree_bytes = options.max_tree_bytes / static_cast<size_t>(members);
    try {
      if (m == 0) {
        plans[k] = query_cbs_mp(team, own, true, &stats[k], q);
      } else {
        Team private_team(scenarios[k]);
        if (auto err = private_team.prepare(own)) {
          plans[k] = failed_plan(status_for_error(err->code), *err);
        } else {
          plans[k] = query_cbs_mp(private_team, own, true, &stats[k], q);
        }
      }
    } catch (...) {
      errors[k] = std::current_exception();
    }
    gate.ended(m);
  };
  std::vector<std::thread> threads;
  for (int m = 1; m < members; ++m) threads.emplace_back(run, m);
  run(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  // No answer: member 0's outcome, on the request's own roadmaps.
  const int w = std::max(gate.winner(), 0);
  const auto k = static_cast<size_t>(w);
  CbsMpStats& out = stats[k];
  out.portfolio_member = w;
  out.portfolio_wait_s = gate.waited_s(w);
  if (stats_out) *stats_out = out;
  if (w != 0) {
    // The plan's figures are its member's search and roadmaps; the request's
    // roadmaps are as member 0 left them.
    if (Progress* p = stop.progress()) {
      p->conflict_tree_nodes.store(out.ct_expanded, std::memory_order_relaxed);
      p->best_cost.store(plans[k].cost, std::memory_order_relaxed);
    }
  }
  return std::move(plans[k]);
}

}  // namespace

Plan plan_cbs_mp(const Scenario& scenario, const std::atomic<bool>* cancel, CbsMpStats* stats_out) {
  PlanContext context;
  context.cancel = cancel;
  return plan_cbs_mp(scenario, context, stats_out);
}

Plan plan_cbs_mp(const Scenario& scenario, const PlanContext& context, CbsMpStats* stats_out) {
  const auto t0 = Clock::now();
  CbsMpStats local;
  CbsMpStats& stats = stats_out ? *stats_out : local;
  auto finish = [&](Plan p) {
    p.algorithm = Algorithm::kCbsMp;
    p.objective = scenario.planner.objective;
    p.time_step = scenario.planner.time_step;
    p.stats.planning_time_s = seconds_since(t0);
    p.stats.conflict_tree_nodes = stats.ct_expanded;
    p.stats.conflict_tree_generated = stats.ct_generated;
    p.stats.low_level_expansions = stats.low_level_expansions;
    p.stats.low_level_s = stats.low_level_s;
    p.stats.conflict_detection_s = stats.conflict_detection_s;
    p.stats.roadmap_growth_s = stats.roadmap_growth_s;
    p.stats.roadmap_growths = stats.roadmap_growths;
    p.stats.improve_s = stats.improve_s;
    if (scenario.planner.portfolio > 1 && p.status == Status::kSolved)
      p.stats.portfolio_member = stats.portfolio_member;
    return p;
  };
  // The deadline runs from here: the checks and the collision world count.
  Termination stop(scenario.planner.time_limit, context.cancel, context.progress);
  std::shared_ptr<const CollisionWorld> world =
      context.roadmaps ? context.roadmaps->world() : nullptr;
  if (auto err = Team::check_request(scenario, context.limits, &stop, &world))
    return finish(failed_plan(status_for_error(err->code), *err));
  // A portfolio's members plan on one thread each, member 0 too, so that
  // their work counts do not depend on timing.
  const bool one_thread = scenario.planner.portfolio > 1 && scenario.planner.threads != 1;
  Scenario single;
  if (one_thread) {
    single = scenario;
    single.planner.threads = 1;
  }
  Team team(one_thread ? single : scenario, context.roadmaps, world);
  team.set_max_roadmap_vertices(context.limits.max_roadmap_vertices);
  const auto g0 = Clock::now();
  auto err = team.prepare(stop);
  stats.roadmap_growth_s += seconds_since(g0);
  if (err) {
    Plan p = failed_plan(status_for_error(err->code), *err);
    p.stats.roadmap_vertices = team.roadmap_sizes();
    return finish(p);
  }
  if (std::optional<Plan> reused = reuse_plan(team, context)) {
    // A memo kept in memory knows whose plan it was; one read from disk does not (-1).
    stats.portfolio_member = reused->stats.portfolio_member;
    reused->stats = PlanStats{};
    reused->stats.reused = true;
    reused->stats.roadmap_vertices = team.roadmap_sizes();
    return finish(*std::move(reused));
  }
  CbsMpQueryOptions query;
  query.max_tree_bytes = static_cast<size_t>(context.limits.max_tree_memory_mb * 1048576.0);
  Plan plan =
      finish(scenario.planner.portfolio > 1 ? query_portfolio(scenario, team, stop, &stats, query)
                                            : query_cbs_mp(team, stop, true, &stats, query));
  remember_plan(team, context, plan);
  return plan;
}

}  // namespace mrmp
