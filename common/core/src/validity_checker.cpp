#include "mrmp/core/validity_checker.h"

#include "mrmp/core/fcl_geometry.h"

namespace mrmp {

const char* to_string(Validity v) {
  switch (v) {
    case Validity::kValid:
      return "valid";
    case Validity::kNonFinite:
      return "non_finite";
    case Validity::kWrongDimension:
      return "wrong_dimension";
    case Validity::kOutsideCspace:
      return "outside_cspace";
    case Validity::kOutsideBounds:
      return "outside_bounds";
    case Validity::kObstacle:
      return "obstacle";
  }
  return "?";
}

ValidityChecker::ValidityChecker(std::shared_ptr<const CollisionWorld> world,
                                 std::shared_ptr<const MountedRobot> robot)
    : world_(std::move(world)), robot_(std::move(robot)) {
  robot_->model().cspace_bounds(world_->workspace().bounds, &lower_, &upper_);
}

std::unique_ptr<ValidityChecker::Scratch> ValidityChecker::acquire() const {
  {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    if (!pool_.empty()) {
      auto s = std::move(pool_.back());
      pool_.pop_back();
      return s;
    }
  }
  auto s = std::make_unique<Scratch>();
  for (const FclGeometry& g : robot_->geometries())
    s->objects.push_back(std::make_unique<fcl::CollisionObjectd>(g));
  return s;
}

void ValidityChecker::release(std::unique_ptr<Scratch> s) const {
  std::lock_guard<std::mutex> lock(pool_mutex_);
  pool_.push_back(std::move(s));
}

Validity ValidityChecker::check_bounds(const Config& q, std::vector<Transform>* transforms) const {
  const RobotModel& model = robot_->model();
  if (q.size() != model.dof()) return Validity::kWrongDimension;
  if (!q.allFinite()) return Validity::kNonFinite;
  for (int i = 0; i < q.size(); ++i) {
    if (model.is_wrapped(i)) continue;  // any angle is a valid yaw
    if (q[i] < lower_[i] || q[i] > upper_[i]) return Validity::kOutsideCspace;
  }
  robot_->transforms(q, transforms);
  const auto& shapes = model.shapes();
  const Aabb& bounds = world_->workspace().bounds;
  for (size_t i = 0; i < shapes.size(); ++i) {
    if (!bounds.contains(world_aabb(shapes[i].shape, (*transforms)[i])))
      return Validity::kOutsideBounds;
  }
  return Validity::kValid;
}

Validity ValidityChecker::check_bounds(const Config& q) const {
  thread_local std::vector<Transform> transforms;
  return check_bounds(q, &transforms);
}

Validity ValidityChecker::check(const Config& q) const {
  auto scratch = acquire();
  Validity result = check_bounds(q, &scratch->transforms);
  if (result == Validity::kValid) {
    for (size_t i = 0; i < scratch->objects.size(); ++i) {
      fcl::CollisionObjectd* obj = scratch->objects[i].get();
      obj->setTransform(to_fcl(scratch->transforms[i]));
      obj->computeAABB();
      if (world_->collides(obj)) {
        result = Validity::kObstacle;
        break;
      }
    }
  }
  release(std::move(scratch));
  return result;
}

double ValidityChecker::clearance(const Config& q, double enough) const {
  auto scratch = acquire();
  double c = check_bounds(q, &scratch->transforms) == Validity::kValid ? enough : 0.0;
  for (size_t i = 0; i < scratch->objects.size() && c > 0; ++i) {
    fcl::CollisionObjectd* obj = scratch->objects[i].get();
    obj->setTransform(to_fcl(scratch->transforms[i]));
    obj->computeAABB();
    c = world_->distance(obj, c);
  }
  release(std::move(scratch));
  return c;
}

}  // namespace mrmp
