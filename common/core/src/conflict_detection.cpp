#include "mrmp/core/conflict_detection.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrmp {

namespace {

// Boxes are filters in front of the narrow phase, so they must never be
// tighter than the robots: pairs whose boxes are less than kMargin apart are
// always narrow-phase checked (well above FCL's GJK tolerance, 1e-6), and
// boxes obtained by translation are widened by their rounding error.
constexpr double kMargin = 1e-4;

const Config& at(const std::vector<Config>& samples, long k) {
  return samples[std::min(static_cast<size_t>(k), samples.size() - 1)];
}

bool overlap(const Aabb& a, const Aabb& b) {
  return (a.min.array() <= b.max.array() + kMargin).all() &&
         (b.min.array() <= a.max.array() + kMargin).all();
}

bool same(const Config& a, const Config& b) {
  return a.size() == b.size() && a == b;
}

// The world AABB of one robot at q (robot_aabb), computed cheaply where it can
// be. A mobile robot's box at q is its box at the same rotation and zero
// position, translated by the base's rotation of q's position: the box for the
// last rotation is kept, so robots that move without turning (holonomic ones
// always) cost a translation. A serial chain's box is kept for the last q.
class BoxCache {
 public:
  explicit BoxCache(const MountedRobot& robot) : robot_(&robot) {
    switch (robot.model().kind()) {
      case RobotKind::kHolonomic2d:
      case RobotKind::kPlanar:
        position_dims_ = 2;
        break;
      case RobotKind::kFreeFlyer:
        position_dims_ = 3;
        break;
      case RobotKind::kSerialChain:
        position_dims_ = 0;
        break;
    }
  }

  Aabb operator()(const Config& q) {
    const Eigen::Index rot = q.size() - position_dims_;
    if (!valid_ || key_.size() != rot || key_ != q.tail(rot)) {
      key_ = q.tail(rot);
      zeroed_ = q;
      zeroed_.head(position_dims_).setZero();
      box_ = robot_aabb(*robot_, zeroed_, &tf_);
      valid_ = true;
    }
    if (position_dims_ == 0) return box_;
    Vec3 p = Vec3::Zero();
    p.head(position_dims_) = q.head(position_dims_);
    const Vec3 shift = robot_->base().linear() * p;
    const double err = 1e-12 * (1.0 + shift.cwiseAbs().maxCoeff() + box_.max.cwiseAbs().maxCoeff() +
                                box_.min.cwiseAbs().maxCoeff());
    return {box_.min + shift - Vec3::Constant(err), box_.max + shift + Vec3::Constant(err)};
  }

 private:
  const MountedRobot* robot_;
  int position_dims_ = 0;
  bool valid_ = false;
  Config key_, zeroed_;
  Aabb box_{Vec3::Zero(), Vec3::Zero()};
  std::vector<Transform> tf_;
};

}  // namespace

struct ConflictDetector::Broadphase {
  std::vector<BoxCache> boxes;
  std::vector<Aabb> step_boxes;  // per agent, for the current step
  std::vector<size_t> order;     // agents by step_boxes[a].min.x
  std::vector<std::pair<size_t, size_t>> candidates;
  std::vector<std::vector<Aabb>> substep_boxes;  // per agent, the current step's sub-steps
  std::vector<long> substep_boxes_step;          // the step substep_boxes[a] belongs to
  std::vector<char> in_conflict;                 // n * n

  // Agent a's box at sub-step k0 + s of step t.
  const Aabb& substep_box(size_t a, long t, long k0, long s, const std::vector<Config>& samples) {
    auto& boxes_a = substep_boxes[a];
    if (substep_boxes_step[a] != t) {
      substep_boxes_step[a] = t;
      for (Aabb& b : boxes_a) b.min.x() = std::numeric_limits<double>::quiet_NaN();
    }
    Aabb& b = boxes_a[static_cast<size_t>(s)];
    if (std::isnan(b.min.x())) b = boxes[a](at(samples, k0 + s));
    return b;
  }
};

ConflictDetector::ConflictDetector(std::vector<std::shared_ptr<const MountedRobot>> robots,
                                   int substeps)
    : robots_(std::move(robots)), substeps_(substeps), broadphase_(std::make_unique<Broadphase>()) {
  Broadphase& bp = *broadphase_;
  const size_t n = robots_.size();
  for (const auto& r : robots_) bp.boxes.emplace_back(*r);
  bp.step_boxes.resize(n);
  bp.order.resize(n);
  for (size_t a = 0; a < n; ++a) bp.order[a] = a;
  bp.substep_boxes.assign(n, std::vector<Aabb>(static_cast<size_t>(substeps_) + 1));
  bp.substep_boxes_step.assign(n, -1);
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
  bp.in_conflict.assign(n * n, 0);
  std::fill(bp.substep_boxes_step.begin(), bp.substep_boxes_step.end(), -1);
  if (num_conflicts) *num_conflicts = 0;
  for (long t = 0; t < std::max(steps, 1L); ++t) {
    const long k0 = t * substeps_;
    const long k1 = std::min(k0 + substeps_, std::max(last, k0));
    // Each agent's box over the step: its box at the step's start, grown by
    // the most any of its points can move during the step.
    for (size_t a = 0; a < n; ++a) {
      const Config& q0 = at(*samples[a], k0);
      const Config& q1 = at(*samples[a], k1);
      Aabb box = bp.boxes[a](q0);
      const double grow = (same(q0, q1) ? 0.0 : robots_[a]->model().max_displacement(q0, q1));
      box.min.array() -= grow;
      box.max.array() += grow;
      bp.step_boxes[a] = box;
    }
    // Sweep and prune along x; the order of the last step is nearly sorted.
    std::vector<size_t>& order = bp.order;
    for (size_t i = 1; i < n; ++i) {
      const size_t a = order[i];
      const double x = bp.step_boxes[a].min.x();
      size_t j = i;
      for (; j > 0 && bp.step_boxes[order[j - 1]].min.x() > x; --j) order[j] = order[j - 1];
      order[j] = a;
    }
    bp.candidates.clear();
    for (size_t i = 0; i < n; ++i) {
      const Aabb& bi = bp.step_boxes[order[i]];
      for (size_t j = i + 1; j < n; ++j) {
        const Aabb& bj = bp.step_boxes[order[j]];
        if (bj.min.x() > bi.max.x() + kMargin) break;
        if (overlap(bi, bj)) {
          bp.candidates.emplace_back(std::min(order[i], order[j]), std::max(order[i], order[j]));
        }
      }
    }
    if (bp.candidates.empty()) continue;
    std::sort(bp.candidates.begin(), bp.candidates.end());
    std::optional<TeamConflict> best;
    // Each sub-step belongs to one step; the last step also owns its end.
    const long k_end = t + 1 >= steps ? k1 : k1 - 1;
    for (const auto& [i, j] : bp.candidates) {
      if (bp.in_conflict[i * n + j]) continue;  // already counted
      for (long k = k0; k <= k_end; ++k) {
        if (!num_conflicts && best && k >= best->substep) break;
        // The exact boxes at the sub-step first: most candidate pairs are
        // apart at most sub-steps, and a box costs less than the narrow phase.
        if (!overlap(bp.substep_box(i, t, k0, k - k0, *samples[i]),
                     bp.substep_box(j, t, k0, k - k0, *samples[j])))
          continue;
        ++narrow_calls_;
        if (robots_collide(*robots_[i], at(*samples[i], k), *robots_[j], at(*samples[j], k))) {
          if (!best || k < best->substep) best = TeamConflict{i, j, k};
          if (!bp.in_conflict[i * n + j] && num_conflicts) ++*num_conflicts;
          bp.in_conflict[i * n + j] = 1;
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
