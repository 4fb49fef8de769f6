// Collision checking with FCL: static obstacles in a broadphase manager, a
// thread-safe validity checker per mounted robot, and a motion validator.
#pragma once

// One header per concept; this one includes them all, and the headers it
// always included, for code that relies on them.
#include <fcl/fcl.h>

#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "mrmp/core/collision_world.h"
#include "mrmp/core/fcl_geometry.h"
#include "mrmp/core/motion_validator.h"
#include "mrmp/core/mounted_robot.h"
#include "mrmp/core/robot_collision.h"
#include "mrmp/core/robot_model.h"
#include "mrmp/core/scenario.h"
#include "mrmp/core/validity_checker.h"
