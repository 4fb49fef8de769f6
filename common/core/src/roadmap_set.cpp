#include "mrmp/core/roadmap_set.h"

#include <sstream>
#include <utility>

#include "mrmp/core/hash.h"
#include "mrmp/core/validity_checker.h"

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

}  // namespace mrmp
