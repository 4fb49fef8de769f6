// One agent of a prepared team: its robot, roadmap, and start and goal vertices.
#pragma once

#include <memory>

#include "mrmp/core/mounted_robot.h"
#include "mrmp/core/roadmap.h"
#include "mrmp/core/scenario.h"

namespace mrmp {

struct TeamAgent {
  const Agent* agent = nullptr;
  std::shared_ptr<const MountedRobot> robot;
  Prm* prm = nullptr;
  int start = -1;  // roadmap vertex
  int goal = -1;
};

}  // namespace mrmp
