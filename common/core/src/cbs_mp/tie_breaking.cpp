#include "tie_breaking.h"

namespace mrmp::cbs_mp_detail {

namespace {

std::vector<const RoadmapEnvironment::Path*> others_of(
    size_t agent, const std::vector<RoadmapEnvironment::Path>& current) {
  std::vector<const RoadmapEnvironment::Path*> others;
  for (size_t a = 0; a < current.size(); ++a) {
    if (a != agent && current[a].planned()) others.push_back(&current[a]);
  }
  return others;
}

}  // namespace

RoadmapEnvironment::ConflictCounter::ConflictCounter(RoadmapEnvironment& env, size_t agent,
                                                     const std::vector<Path>& current)
    : env_(env),
      agent_(agent),
      rm_(env.team_.agents()[agent].prm->roadmap()),
      model_(env.team_.agents()[agent].robot->model()),
      others_(others_of(agent, current)),
      boxes_(env.vertex_boxes(agent)),
      precise_conflicts_(env.suboptimality_ > 1.0) {}

int RoadmapEnvironment::ConflictCounter::exact_conflicts(int u, int v, int t0_step, int steps,
                                                         Aabb box) {
  const Config& qu = rm_.vertex(u);
  const Config& qv = rm_.vertex(v);
  const double grow = (u == v ? 0.0 : model_.max_displacement(qu, qv)) + kBoxMargin;
  box.min.array() -= grow;
  box.max.array() += grow;
  int n = 0;
  for (const Path* o : others_) {
    if (!overlap(box, (*o)->bounds)) continue;
    const std::vector<Aabb>& chunks = (*o)->chunk_boxes;
    const std::vector<PlacedRobot>& at_step = (*o)->step_placed;
    for (int k = 1; k <= steps; ++k) {
      const size_t sk = static_cast<size_t>(t0_step + k);
      if (!overlap(box, chunks[std::min(sk / kChunk, chunks.size() - 1)])) continue;
      if (robots_may_touch(env_.motion_placed(agent_, u, v, k, steps),
                           at_step[std::min(sk, at_step.size() - 1)]))
        ++n;
    }
  }
  return n;
}

int RoadmapEnvironment::ConflictCounter::operator()(int u, int v, int t0_step, int steps) {
  if (others_.empty()) return 0;
  Aabb box = boxes_[static_cast<size_t>(u)];
  box.min = box.min.cwiseMin(boxes_[static_cast<size_t>(v)].min);
  box.max = box.max.cwiseMax(boxes_[static_cast<size_t>(v)].max);
  if (env_.exact_counts_) return exact_conflicts(u, v, t0_step, steps, box);
  // With the focal low level, the robot's box at each whole step, as
  // the others' are (interpolated between the end vertices' boxes:
  // exact for a robot that only translates, and only a tie-break count
  // anyway); with exact A*, the motion's box (coarser, and the answers
  // stay the tested ones). Either lies inside `box`.
  mine_.assign(static_cast<size_t>(steps) + 1, box);
  if (precise_conflicts_) {
    const Aabb& bu = boxes_[static_cast<size_t>(u)];
    const Aabb& bv = boxes_[static_cast<size_t>(v)];
    for (int t = 1; t <= steps; ++t) {
      const double s = u == v ? 1.0 : static_cast<double>(t) / steps;
      mine_[static_cast<size_t>(t)].min = (1.0 - s) * bu.min + s * bv.min;
      mine_[static_cast<size_t>(t)].max = (1.0 - s) * bu.max + s * bv.max;
    }
  }
  return box_conflicts(t0_step, steps, box);
}

int RoadmapEnvironment::ConflictCounter::box_conflicts(int t0_step, int steps,
                                                       const Aabb& box) const {
  int n = 0;
  for (const Path* o : others_) {
    if (!overlap(box, (*o)->bounds)) continue;  // else no step box can overlap
    const std::vector<Aabb>& chunks = (*o)->chunk_boxes;
    const std::vector<Aabb>& steps_of = (*o)->step_boxes;
    // Steps are looked at only in chunks whose box meets `box`: the
    // others' step boxes lie in their chunk's, and `mine_` in `box`.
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
          const Aabb& m = mine_[static_cast<size_t>(k)];
          if ((m.min.array() <= ob.max.array()).all() && (ob.min.array() <= m.max.array()).all())
            ++n;
        }
      }
      t = end + 1;
    }
  }
  return n;
}

}  // namespace mrmp::cbs_mp_detail
