#include "mrmp/core/portfolio.h"

#include <chrono>
#include <stdexcept>
#include <string>

namespace mrmp {

namespace {
// How often a waiting member looks at its stop condition.
constexpr auto kPoll = std::chrono::milliseconds(5);
}  // namespace

PortfolioGate::PortfolioGate(int members)
    : members_(static_cast<size_t>(members)), aborts_(new std::atomic<bool>[members_.size()]) {
  if (members < 1) {
    throw std::invalid_argument("[mrmp::PortfolioGate] a portfolio needs a member, got " +
                                std::to_string(members));
  }
  for (size_t m = 0; m < members_.size(); ++m) aborts_[m].store(false);
}

bool PortfolioGate::beaten(int m, long m_at) const {
  for (int n = 0; n < members(); ++n) {
    const Member& o = members_[static_cast<size_t>(n)];
    if (n != m && o.state == State::kSolved && before(o.solved_at, n, m_at, m)) return true;
  }
  return false;
}

void PortfolioGate::decide(int m) {
  winner_ = m;
  for (int n = 0; n < members(); ++n) {
    if (n != m) aborts_[static_cast<size_t>(n)].store(true, std::memory_order_relaxed);
  }
  cv_.notify_all();
}

bool PortfolioGate::proceed(int m, long done, const StopFn& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mu_);
  Member& self = members_[static_cast<size_t>(m)];
  self.done = std::max(self.done, done);
  cv_.notify_all();
  // Every other member has done as much, or has its outcome.
  auto caught_up = [&] {
    for (int n = 0; n < members(); ++n) {
      const Member& o = members_[static_cast<size_t>(n)];
      if (n != m && o.state == State::kRunning && o.done < done) return false;
    }
    return true;
  };
  // Only member 0 waits: the others' roadmaps are their own, so how far past
  // the answer they get changes nothing, and they run at full speed.
  bool stopped = false;
  while (m == 0 && winner_ < 0 && !caught_up()) {
    if (stop && stop()) {
      stopped = true;
      break;
    }
    cv_.wait_for(lock, kPoll);
  }
  self.waited_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (winner_ >= 0) return winner_ == m;
  // A plan m finds from here takes at least done + 1.
  return !stopped && !beaten(m, done + 1);
}

bool PortfolioGate::solved(int m, long work, const StopFn& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mu_);
  Member& self = members_[static_cast<size_t>(m)];
  self.state = State::kSolved;
  self.solved_at = work;
  cv_.notify_all();
  // Every member that could still find a plan before m's has done enough
  // work to have found it: a lower member as much as m, a higher one one
  // unit less (with m's work, m wins the tie).
  auto known = [&] {
    for (int n = 0; n < members(); ++n) {
      const Member& o = members_[static_cast<size_t>(n)];
      if (n == m || o.state != State::kRunning) continue;
      if (o.done < (n < m ? work : work - 1)) return false;
    }
    return true;
  };
  while (winner_ < 0 && !known() && !beaten(m, work)) {
    if (stop && stop()) break;  // the deadline: the best plan found so far
    cv_.wait_for(lock, kPoll);
  }
  self.waited_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (winner_ < 0 && !beaten(m, work)) decide(m);
  return winner_ == m;
}

void PortfolioGate::ended(int m) {
  std::lock_guard<std::mutex> lock(mu_);
  Member& self = members_[static_cast<size_t>(m)];
  if (self.state == State::kRunning) self.state = State::kEnded;
  cv_.notify_all();
}

int PortfolioGate::winner() const {
  std::lock_guard<std::mutex> lock(mu_);
  return winner_;
}

double PortfolioGate::waited_s(int m) const {
  std::lock_guard<std::mutex> lock(mu_);
  return members_[static_cast<size_t>(m)].waited_s;
}

}  // namespace mrmp
