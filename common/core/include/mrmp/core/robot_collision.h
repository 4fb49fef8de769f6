// Robot-robot contact: two mounted robots at configurations, or placed once
// for many checks against each other.
#pragma once

#include <vector>

#include "mrmp/core/mounted_robot.h"

namespace mrmp {

// True if robot a at qa touches robot b at qb. Both configurations must be finite.
bool robots_collide(const MountedRobot& a, const Config& qa, const MountedRobot& b,
                    const Config& qb);

// One robot at one configuration, its shapes placed once: for checking many
// configurations of another robot against it (constraints in the planners).
struct PlacedRobot {
  const MountedRobot* robot = nullptr;
  std::vector<Transform> transforms;
};
PlacedRobot place(const MountedRobot& robot, const Config& q);
bool robots_collide(const MountedRobot& a, const Config& qa, const PlacedRobot& b);
bool robots_collide(const PlacedRobot& a, const PlacedRobot& b);
// robots_collide, except that two boxes FCL's separating-axis test (of its
// OBB bounding volumes) does not find apart count as touching: they overlap,
// or are within about 1e-6 m. Faster than FCL's box-box contact test; for
// counting conflicts in the focal low level, not for validity.
bool robots_may_touch(const PlacedRobot& a, const PlacedRobot& b);
// Whether some shape of `a`, each moved by up to `grow`, may reach a shape of
// `b`: their bounding spheres meet. False proves the two cannot touch.
bool spheres_near(const PlacedRobot& a, const PlacedRobot& b, double grow);

}  // namespace mrmp
