// Conflicts and their splits: the two-way split with its collision
// interval, target conflicts, weaker retries and the complete three-way
// split (the constraints each child adds).
#include "environment.h"

namespace mrmp::cbs_mp_detail {

std::optional<RoadmapEnvironment::Conflict> RoadmapEnvironment::first_conflict(
    const std::vector<Path>& paths, long* num_conflicts) {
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
  // moving robot's detours lengthen (a long chain of nodes on one pair). Its
  // split loses no plan: in any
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
    // of the interval's steps would make each motion check meet ten times
    // as many constraints, and the arms' searches slow down with them.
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

std::optional<RoadmapEnvironment::Conflict> RoadmapEnvironment::weaker_conflict(
    const Conflict& c) const {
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

std::vector<CbsChild<RoadmapEnvironment::Constraint>> RoadmapEnvironment::constraints_from_conflict(
    const Conflict& c) const {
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

}  // namespace mrmp::cbs_mp_detail
