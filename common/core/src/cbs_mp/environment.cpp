// The roadmap environment's paths and its low level's outer loop (the lazy
// edge checks and the concurrent calls' bookkeeping).
#include "environment.h"

#include "mrmp/core/team.h"

namespace mrmp::cbs_mp_detail {

size_t RoadmapEnvironment::path_bytes(const Path& p) const {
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

bool RoadmapEnvironment::low_level(size_t agent, const std::vector<Constraint>& constraints,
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

void RoadmapEnvironment::discard_low_level(size_t agent) {
  ++stats_.side_by_side_discarded;
  stats_.edges_restored += static_cast<long>(removed_[agent].size());
  team_.agents()[agent].prm->restore_edges(removed_[agent]);
  removed_[agent].clear();
}

std::shared_ptr<RoadmapEnvironment::PathData> RoadmapEnvironment::path_data(
    const TeamAgent& ta, const SpaceTimeResult& r, std::vector<Transform>* tf) const {
  const MountedRobot& robot = *ta.robot;
  auto d = std::make_shared<PathData>();
  d->states = r.path;
  d->lower_bound = r.lower_bound;
  d->samples = sample_path(*ta.prm, r.path, kSubsteps);
  for (size_t k = 0; k < d->samples.size(); k += kSubsteps) {
    d->step_boxes.push_back(robot_aabb(robot, d->samples[k], tf));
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
  return d;
}

std::vector<std::shared_ptr<const MountedRobot>> RoadmapEnvironment::robots(const Team& team) {
  std::vector<std::shared_ptr<const MountedRobot>> r;
  for (const TeamAgent& a : team.agents()) r.push_back(a.robot);
  return r;
}

bool RoadmapEnvironment::any_loose_box(const Team& team) {
  for (const TeamAgent& a : team.agents()) {
    if (a.robot->model().kind() != RobotKind::kHolonomic2d) return true;
  }
  return false;
}

}  // namespace mrmp::cbs_mp_detail
