// A request's deadline and cancellation, checked inside every planner loop.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>

#include "mrmp/core/plan.h"
#include "mrmp/core/progress.h"
#include "mrmp/core/roadmap.h"

namespace mrmp {

// Deadline and cancellation, checked inside every planner loop.
class Termination {
 public:
  // `seconds` is taken as given when in [0, kMaxSeconds]; a negative or NaN
  // one as 0 (already expired) and a larger one as kMaxSeconds, so that the
  // conversion to the clock's ticks never overflows (check_request refuses
  // such time limits; the deadline may be set before it runs).
  static constexpr double kMaxSeconds = 1e8;
  Termination(double seconds, const std::atomic<bool>* cancel, Progress* progress = nullptr)
      : deadline_(std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(seconds >= 0 ? std::min(seconds, kMaxSeconds)
                                                                 : 0.0))),
        cancel_(cancel),
        progress_(progress) {}
  // The outer deadline and cancellation, and also `abort` (a portfolio
  // member's: see plan_cbs_mp), reporting progress to `progress`.
  Termination(const Termination& outer, const std::atomic<bool>* abort, Progress* progress)
      : deadline_(outer.deadline_), cancel_(outer.cancel_), abort_(abort), progress_(progress) {}
  // Where planners report progress; null when nobody listens.
  Progress* progress() const { return progress_; }
  bool cancelled() const { return cancel_ && cancel_->load(std::memory_order_relaxed); }
  bool expired() const { return std::chrono::steady_clock::now() >= deadline_; }
  bool aborted() const { return abort_ && abort_->load(std::memory_order_relaxed); }
  bool stop() const { return cancelled() || aborted() || expired(); }
  StopFn fn() const {
    return [this] { return stop(); };
  }
  Status stop_status() const { return cancelled() ? Status::kCancelled : Status::kTimeout; }
  std::chrono::steady_clock::time_point deadline() const { return deadline_; }

 private:
  std::chrono::steady_clock::time_point deadline_;
  const std::atomic<bool>* cancel_;
  const std::atomic<bool>* abort_ = nullptr;
  Progress* progress_;
};

}  // namespace mrmp
