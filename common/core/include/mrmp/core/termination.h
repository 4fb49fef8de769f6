// A request's deadline and cancellation, checked inside every planner loop.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>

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
  // `work_budget` > 0 also ends the work, as a timeout, at that many checks
  // of expired(): a deadline in units of work, so that a test's outcome does
  // not depend on the machine's speed (PlanContext::work_budget).
  Termination(double seconds, const std::atomic<bool>* cancel, Progress* progress = nullptr,
              long work_budget = 0)
      : deadline_(std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(clamp_seconds(seconds * time_scale())))),
        cancel_(cancel),
        progress_(progress),
        work_budget_(work_budget),
        checks_(work_budget > 0 ? std::make_shared<std::atomic<long>>(0) : nullptr) {}
  // The outer deadline, work budget and cancellation, and also `abort` (a
  // portfolio member's: see plan_cbs_mp), reporting progress to `progress`.
  Termination(const Termination& outer, const std::atomic<bool>* abort, Progress* progress)
      : deadline_(outer.deadline_),
        cancel_(outer.cancel_),
        abort_(abort),
        progress_(progress),
        work_budget_(outer.work_budget_),
        checks_(outer.checks_) {}
  // The outer one with its deadline moved to `by` when that is earlier:
  // anytime mode improves its plan until shortly before the request's
  // deadline, so that the answer leaves by the deadline.
  Termination(const Termination& outer, std::chrono::steady_clock::time_point by)
      : deadline_(std::min(outer.deadline_, by)),
        cancel_(outer.cancel_),
        abort_(outer.abort_),
        progress_(outer.progress_),
        work_budget_(outer.work_budget_),
        checks_(outer.checks_) {}
  // Where planners report progress; null when nobody listens.
  Progress* progress() const { return progress_; }
  bool cancelled() const { return cancel_ && cancel_->load(std::memory_order_relaxed); }
  bool expired() const {
    if (checks_ && checks_->fetch_add(1, std::memory_order_relaxed) + 1 >= work_budget_)
      return true;
    return std::chrono::steady_clock::now() >= deadline_;
  }
  // A test-only hook: MRMP_TEST_TIME_SCALE=s makes every planner deadline s
  // times its time_limit (0.1: as if the planner were 10x slower; 10: as if
  // 10x faster), so that a test suite can show its outcomes do not depend on
  // the machine's speed. 1 when unset or not a positive number.
  static double time_scale();
  bool aborted() const { return abort_ && abort_->load(std::memory_order_relaxed); }
  bool stop() const { return cancelled() || aborted() || expired(); }
  StopFn fn() const {
    return [this] { return stop(); };
  }
  Status stop_status() const { return cancelled() ? Status::kCancelled : Status::kTimeout; }
  std::chrono::steady_clock::time_point deadline() const { return deadline_; }

 private:
  static double clamp_seconds(double seconds) {
    return seconds >= 0 ? std::min(seconds, kMaxSeconds) : 0.0;  // NaN: 0
  }
  std::chrono::steady_clock::time_point deadline_;
  const std::atomic<bool>* cancel_;
  const std::atomic<bool>* abort_ = nullptr;
  Progress* progress_;
  long work_budget_ = 0;
  std::shared_ptr<std::atomic<long>> checks_;  // shared by the inner Terminations
};

}  // namespace mrmp
