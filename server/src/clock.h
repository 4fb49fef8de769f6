// The daemon's clock: a steady one, since deadlines, ages and elapsed times
// must not jump with the wall clock.
#pragma once

#include <chrono>

namespace mrmp::server {

using Clock = std::chrono::steady_clock;

inline double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace mrmp::server
