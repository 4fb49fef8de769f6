// The roadmaps of one workspace, shared by the agents and requests that plan on them.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "mrmp/core/collision_world.h"
#include "mrmp/core/motion_validator.h"
#include "mrmp/core/mounted_robot.h"
#include "mrmp/core/plan_memo.h"
#include "mrmp/core/roadmap.h"
#include "mrmp/core/scenario.h"

namespace mrmp {

// The key under which agents share a roadmap: the model, its mounting (for
// arms) and the time step the roadmap's edges are counted in.
std::string roadmap_key(const Agent& agent, const RobotModel& model, double time_step);

// Roadmaps of one workspace, keyed by roadmap_key. A Team builds a private set
// per request; the daemon keeps one per workspace so that roadmaps grow across
// requests. Not thread-safe: one request uses a set at a time.
class RoadmapSet {
 public:
  RoadmapSet(const RoadmapSet&) = delete;
  RoadmapSet& operator=(const RoadmapSet&) = delete;
  explicit RoadmapSet(const Workspace& workspace);
  // On a world already built (of the workspace the set is for).
  explicit RoadmapSet(std::shared_ptr<const CollisionWorld> world);
  const std::shared_ptr<const CollisionWorld>& world() const { return world_; }
  // The roadmap for `key`, created empty (sampler seeded from `seed` and the
  // key) when the set has none.
  Prm& get(const std::string& key, const std::shared_ptr<const MountedRobot>& robot,
           const PlannerOptions& options);
  void put(const std::string& key, std::unique_ptr<Prm> prm);
  // Where a roadmap missing from the set is looked for first (the daemon's
  // snapshot store): given the key, the robot, the options and the motion
  // validator the roadmap must use, returns a stored roadmap or nullptr.
  using Loader = std::function<std::unique_ptr<Prm>(
      const std::string& key, const std::shared_ptr<const MountedRobot>& robot,
      const PlannerOptions& options, std::shared_ptr<const MotionValidator> motion)>;
  void set_loader(Loader loader) { loader_ = std::move(loader); }
  // Called by a planning team each time it built or grew one of these
  // roadmaps, in the planning thread, before planning goes on (the daemon
  // copies a snapshot there and writes it in the background).
  using GrowthObserver = std::function<void(const Prm&)>;
  void set_growth_observer(GrowthObserver observer) { observer_ = std::move(observer); }
  void grew(const Prm& prm) const {
    if (observer_) observer_(prm);
  }
  const std::map<std::string, std::unique_ptr<Prm>>& roadmaps() const { return roadmaps_; }
  long total_vertices() const;
  // Solved plans of requests on these roadmaps (see plan_memo.h).
  PlanMemo& plans() { return plans_; }
  const PlanMemo& plans() const { return plans_; }

 private:
  std::shared_ptr<const CollisionWorld> world_;
  std::map<std::string, std::unique_ptr<Prm>> roadmaps_;
  Loader loader_;
  GrowthObserver observer_;
  PlanMemo plans_;
};

}  // namespace mrmp
