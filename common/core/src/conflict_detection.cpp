#include "mrmp/core/conflict_detection.h"

#include <algorithm>

namespace mrmp {

namespace {

// An FCL object whose world AABB we set ourselves (the swept box of a step).
class SweptProxy : public fcl::CollisionObjectd {
 public:
  explicit SweptProxy(const FclGeometry& g) : fcl::CollisionObjectd(g) {}
  void set_box(const Aabb& box) { aabb = fcl::AABBd(box.min, box.max); }
};

const Config& at(const std::vector<Config>& samples, long k) {
  return samples[std::min(static_cast<size_t>(k), samples.size() - 1)];
}

struct Candidates {
  std::vector<std::pair<size_t, size_t>> pairs;
};

bool overlap_callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* c = static_cast<Candidates*>(data);
  const auto i = reinterpret_cast<size_t>(a->getUserData());
  const auto j = reinterpret_cast<size_t>(b->getUserData());
  if (i != j) c->pairs.emplace_back(std::min(i, j), std::max(i, j));
  return false;  // collect every overlapping pair
}

}  // namespace

struct ConflictDetector::Broadphase {
  std::vector<std::unique_ptr<SweptProxy>> proxies;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::vector<Transform> transforms;
};

ConflictDetector::ConflictDetector(std::vector<std::shared_ptr<const MountedRobot>> robots,
                                   int substeps)
    : robots_(std::move(robots)), substeps_(substeps), broadphase_(std::make_unique<Broadphase>()) {
  auto dummy = std::make_shared<fcl::Sphered>(1.0);
  for (size_t a = 0; a < robots_.size(); ++a) {
    broadphase_->proxies.push_back(std::make_unique<SweptProxy>(dummy));
    broadphase_->proxies.back()->setUserData(reinterpret_cast<void*>(a));
    broadphase_->manager.registerObject(broadphase_->proxies.back().get());
  }
  broadphase_->manager.setup();
}

ConflictDetector::~ConflictDetector() = default;

std::optional<TeamConflict> ConflictDetector::first_conflict(
    const std::vector<const std::vector<Config>*>& samples, long* num_conflicts) const {
  const size_t n = robots_.size();
  long last = 0;
  for (const auto* s : samples) last = std::max(last, static_cast<long>(s->size()) - 1);
  const long steps = (last + substeps_ - 1) / substeps_;
  Broadphase& bp = *broadphase_;
  std::optional<TeamConflict> first;
  std::vector<char> in_conflict(n * n, 0);
  if (num_conflicts) *num_conflicts = 0;
  for (long t = 0; t < std::max(steps, 1L); ++t) {
    const long k0 = t * substeps_;
    const long k1 = std::min(k0 + substeps_, std::max(last, k0));
    for (size_t a = 0; a < n; ++a) {
      const MountedRobot& r = *robots_[a];
      const Config& q0 = at(*samples[a], k0);
      Aabb box = robot_aabb(r, q0, &bp.transforms);
      const double grow = r.model().max_displacement(q0, at(*samples[a], k1));
      box.min.array() -= grow;
      box.max.array() += grow;
      bp.proxies[a]->set_box(box);
    }
    bp.manager.update();
    Candidates candidates;
    bp.manager.collide(&candidates, overlap_callback);
    if (candidates.pairs.empty()) continue;
    std::sort(candidates.pairs.begin(), candidates.pairs.end());
    candidates.pairs.erase(std::unique(candidates.pairs.begin(), candidates.pairs.end()),
                           candidates.pairs.end());
    std::optional<TeamConflict> best;
    // Each sub-step belongs to one step; the last step also owns its end.
    const long k_end = t + 1 >= steps ? k1 : k1 - 1;
    for (const auto& [i, j] : candidates.pairs) {
      if (in_conflict[i * n + j]) continue;  // already counted
      for (long k = k0; k <= k_end; ++k) {
        if (!num_conflicts && best && k >= best->substep) break;
        ++narrow_calls_;
        if (robots_collide(*robots_[i], at(*samples[i], k), *robots_[j], at(*samples[j], k))) {
          if (!best || k < best->substep) best = TeamConflict{i, j, k};
          if (!in_conflict[i * n + j] && num_conflicts) ++*num_conflicts;
          in_conflict[i * n + j] = 1;
          break;
        }
      }
    }
    if (best && !first) {
      first = best;
      if (!num_conflicts) return first;
    }
  }
  return first;
}

std::optional<TeamConflict> ConflictDetector::first_conflict_brute_force(
    const std::vector<const std::vector<Config>*>& samples) const {
  long last = 0;
  for (const auto* s : samples) last = std::max(last, static_cast<long>(s->size()) - 1);
  for (long k = 0; k <= last; ++k) {
    for (size_t i = 0; i < robots_.size(); ++i) {
      for (size_t j = i + 1; j < robots_.size(); ++j) {
        ++narrow_calls_;
        if (robots_collide(*robots_[i], at(*samples[i], k), *robots_[j], at(*samples[j], k))) {
          return TeamConflict{i, j, k};
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace mrmp
