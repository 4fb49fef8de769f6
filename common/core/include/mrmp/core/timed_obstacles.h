// Robots on timed paths, as moving obstacles for one robot's search.
#pragma once

#include <memory>
#include <vector>

#include "mrmp/core/geometry.h"
#include "mrmp/core/mounted_robot.h"
#include "mrmp/core/robot_collision.h"
#include "mrmp/core/robot_model.h"

namespace mrmp {

// Timed paths of robots treated as moving obstacles, sampled at tenths of a
// time step (the instants at which plans are validated). After its last sample
// a robot stays where it is.
class TimedObstacles {
 public:
  // One robot's timed path, placed at every sample once: `samples[k]` is the
  // configuration at sub-step k, `placed[k]` its shapes there and `boxes[k]`
  // their bounds (a filter in front of the narrow phase).
  struct Track {
    std::shared_ptr<const MountedRobot> robot;
    std::vector<Config> samples;
    std::vector<PlacedRobot> placed;
    std::vector<Aabb> boxes;
  };
  static std::shared_ptr<const Track> track(std::shared_ptr<const MountedRobot> robot,
                                            std::vector<Config> samples);

  explicit TimedObstacles(int substeps_per_step = 10) : substeps_(substeps_per_step) {}
  void add(std::shared_ptr<const MountedRobot> robot, std::vector<Config> samples);
  void add(std::shared_ptr<const Track> track);
  // True if `robot` at q touches any obstacle robot at sub-step k.
  bool collides(const MountedRobot& robot, const Config& q, long substep) const;
  // The same, for the robot already placed, with `box` its bounds there.
  bool collides(const PlacedRobot& robot, const Aabb& box, long substep) const;
  // Last sub-step at which `robot` resting at q touches an obstacle robot, or -1.
  long last_collision(const MountedRobot& robot, const Config& q) const;
  // The first whole step from which `robot` may rest at q for good: after
  // last_collision's sub-step.
  int rest_step(const MountedRobot& robot, const Config& q) const;
  int substeps() const { return substeps_; }
  long horizon() const;  // last sub-step at which any obstacle still moves

 private:
  int substeps_;
  std::vector<std::shared_ptr<const Track>> tracks_;
};

}  // namespace mrmp
