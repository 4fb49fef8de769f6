// The lockstep of a CBS-MP portfolio (planner.portfolio). Its members search
// the same request, each on its own thread and roadmaps, and the answer is
// the plan found with the least work, the lowest member breaking ties. Work
// is counted in expansions (the member's low-level and conflict-tree
// expansions: see cbs_mp.cpp), not in time, so the answer is a function of
// the request: each member's search is deterministic, and a plan is only
// taken once no member can still find one with less work.
//
// Member 0 plans on the request's own roadmaps, which outlive the request
// (the daemon's). Before each conflict-tree expansion and each roadmap
// growth it waits until every other member has done as much work, found a
// plan or ended, and it stops at the first such gate past the answer's work.
// So, whatever the timing, what it did to its roadmaps is the same on every
// run. The other members, on private roadmaps, never wait: how far past the
// answer they get changes nothing. A plan of member 0 is the answer at once
// (no other member is behind it); another member's, once member 0 has done
// as much work, which takes as long as member 0 is slower per unit (work
// leaves out lazy edge checks and growth, so the wait can be long).
//
// A member that has done `done` units without a plan finds one, if ever,
// with at least done + 1 (the expansion that finds it counts one).
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <vector>

#include "mrmp/core/roadmap.h"

namespace mrmp {

class PortfolioGate {
 public:
  explicit PortfolioGate(int members);

  int members() const { return static_cast<int>(members_.size()); }

  // Member m has done `done` units of work without a plan and would go on.
  // Member 0 waits for the others as above. False when m's plan can no
  // longer be the answer (another's, found with less work, or as much by a
  // lower member, is), or when `stop` says so while waiting.
  bool proceed(int m, long done, const StopFn& stop);

  // Member m found a plan after `work` units. Waits until the answer is
  // known and returns whether it is m's. When `stop` says so while waiting,
  // the best plan found so far is the answer.
  bool solved(int m, long work, const StopFn& stop);

  // Member m ended without a plan, or after its plan lost.
  void ended(int m);

  // The member whose plan is the answer; -1 while there is none.
  int winner() const;

  // Set for every member but the answer's once it is known: their
  // Termination stops what they are doing.
  const std::atomic<bool>* abort_flag(int m) const { return &aborts_[static_cast<size_t>(m)]; }

  // Seconds member m spent waiting for the others.
  double waited_s(int m) const;

 private:
  enum class State { kRunning, kSolved, kEnded };
  struct Member {
    State state = State::kRunning;
    long done = 0;       // work done without a plan
    long solved_at = 0;  // with kSolved: the work that found the plan
    double waited_s = 0;
  };

  // Whether member n's plan, found at `at`, comes before member m's at `m_at`.
  static bool before(long at, int n, long m_at, int m) {
    return at < m_at || (at == m_at && n < m);
  }
  // Whether some member other than m has a plan before (m_at, m). Under mu_.
  bool beaten(int m, long m_at) const;
  void decide(int m);  // under mu_

  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::vector<Member> members_;
  std::unique_ptr<std::atomic<bool>[]> aborts_;
  int winner_ = -1;
};

}  // namespace mrmp
