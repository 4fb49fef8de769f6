// FNV-1a 64: a small, portable hash (the same value on every platform), for
// seeds, revisions and cache keys. Not for anything adversarial.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mrmp {

constexpr uint64_t kFnvBasis = 1469598103934665603ULL;

inline uint64_t fnv1a(uint64_t h, const void* data, size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t n = 0; n < size; ++n) h = (h ^ p[n]) * 1099511628211ULL;
  return h;
}

}  // namespace mrmp
