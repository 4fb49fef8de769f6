#include "mrmp/core/motion_validator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "mrmp/core/input_checks.h"

namespace mrmp {

MotionValidator::MotionValidator(std::shared_ptr<const ValidityChecker> checker, double resolution)
    : checker_(std::move(checker)), resolution_(resolution) {
  if (!(resolution_ > 0) || !std::isfinite(resolution_)) {
    throw std::invalid_argument("[mrmp::MotionValidator] resolution must be positive");
  }
}

bool MotionValidator::check_motion(const Config& a, const Config& b, int steps) const {
  const RobotModel& model = checker_->robot().model();
  const double reach = model.max_displacement(a, b);
  // Also NaN: no float-to-int overflow, no unbounded sample list.
  if (!(reach / resolution_ < kMaxMotionChecks) || steps > kMaxMotionChecks / 10) return false;
  const long n = std::max<long>(1, static_cast<long>(std::ceil(reach / resolution_)));
  std::vector<double> fractions;
  for (long i = 1; i < n; ++i) fractions.push_back(static_cast<double>(i) / static_cast<double>(n));
  const long sub = 10L * steps;
  for (long i = 1; i < sub; ++i)
    fractions.push_back(static_cast<double>(i) / static_cast<double>(sub));
  std::sort(fractions.begin(), fractions.end());
  fractions.erase(std::unique(fractions.begin(), fractions.end()), fractions.end());
  if (fractions.empty()) return true;
  // Midpoints first: collisions are found sooner than by a sweep.
  std::vector<std::pair<size_t, size_t>> queue{{0, fractions.size()}};
  for (size_t head = 0; head < queue.size(); ++head) {
    const auto [lo, hi] = queue[head];
    if (lo >= hi) continue;
    const size_t mid = lo + (hi - lo) / 2;
    if (!checker_->is_valid(model.interpolate(a, b, fractions[mid]))) return false;
    queue.emplace_back(lo, mid);
    queue.emplace_back(mid + 1, hi);
  }
  return true;
}

double default_motion_resolution(const RobotModel& model, const CollisionWorld& world) {
  const double feature = std::min(model.min_extent(), world.min_obstacle_extent());
  const double r = 0.25 * feature;
  if (!std::isfinite(r) || r <= 0) return 0.05;
  const Aabb& b = world.workspace().bounds;
  const double diagonal = (b.max - b.min).norm();
  const double floor = std::isfinite(diagonal) ? diagonal * kMinResolutionFraction : 0.0;
  return std::min(std::max(r, floor), 0.05);
}

}  // namespace mrmp
