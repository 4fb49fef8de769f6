// Stable signatures of geometry and limits: 64-bit FNV-1a over a canonical
// little-endian byte serialization, the same on every platform and build.
// Names are not hashed (renaming a model or workspace changes nothing);
// geometry, limits and numbers are, to the bit (-0.0 is hashed as 0.0, every
// NaN as one NaN). The snapshot store decides with them whether a stored
// roadmap still fits; the plan memo keys requests with them.
#pragma once

#include <cstdint>
#include <string>

#include "mrmp/core/geometry.h"
#include "mrmp/core/robot_model.h"
#include "mrmp/core/scenario.h"

namespace mrmp {

// Names the serialization and hash below; stored with every snapshot.
inline constexpr const char* kSignatureAlgorithm = "fnv1a64/1";

// Incremental 64-bit FNV-1a over canonical encodings of values.
class SignatureHasher {
 public:
  void bytes(const void* data, size_t size);
  void u8(uint8_t v) { bytes(&v, 1); }
  void u32(uint32_t v);
  void u64(uint64_t v);
  void f64(double v);
  void str(const std::string& s);  // length, then bytes
  void vec3(const Vec3& v);
  void pose(const Pose& p);
  void shape(const Shape& s);  // mesh shapes by content when loaded, else by file name
  uint64_t value() const { return state_; }

 private:
  uint64_t state_ = 14695981039346656037ULL;
};

// The robot model's kind, velocity limits, joints (origins, axes, limits) and
// every collision shape with its frame; the mounting pose; the time step.
uint64_t model_signature(const RobotModel& model, const Pose& mounting, double time_step);

// The workspace bounds and its obstacles, in order.
uint64_t obstacles_signature(const Workspace& workspace);

}  // namespace mrmp
