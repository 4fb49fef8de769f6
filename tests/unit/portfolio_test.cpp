// planner.experimental.portfolio: the lockstep's rules (PortfolioGate, on scripted
// members), and the CBS-MP portfolio's answer checked against each member
// searched alone.
#include "mrmp/core/portfolio.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/plan_memo.h"
#include "mrmp/io/plan_json.h"
#include "mrmp/io/scenario_loader.h"
#include "test_util.h"

namespace mrmp {
namespace {

using test::example;
using test::expect_valid;

StopFn never() {
  return [] { return false; };
}

// A member that does one unit of work per step: it ends after `steps`
// without a plan, or finds one with `solve_at` units (0: never).
struct Script {
  int member;
  long solve_at;  // 0: none
  long steps;     // expansions before giving up when solve_at is 0
  bool answer = false;
  long stopped_at = -1;  // the expansion count at which the gate said no
};

void play(PortfolioGate& gate, Script& s) {
  for (long done = 0;; ++done) {
    if (s.solve_at > 0 && done + 1 == s.solve_at) {
      s.answer = gate.solved(s.member, s.solve_at, never());
      break;
    }
    if (s.solve_at == 0 && done == s.steps) break;
    if (!gate.proceed(s.member, done, never())) {
      s.stopped_at = done;
      break;
    }
  }
  gate.ended(s.member);
}

std::vector<Script> run_scripts(std::vector<Script> scripts) {
  PortfolioGate gate(static_cast<int>(scripts.size()));
  std::vector<std::thread> threads;
  for (Script& s : scripts) threads.emplace_back([&gate, &s] { play(gate, s); });
  for (std::thread& t : threads) t.join();
  return scripts;
}

TEST(PortfolioGate, FewestExpansionsWinAndTheOthersStopThere) {
  // Member 1 finds a plan with 5 units of work, member 0 with 9, member 2 never.
  for (int repeat = 0; repeat < 20; ++repeat) {
    const auto s = run_scripts({{0, 9, 0}, {1, 5, 0}, {2, 0, 100}});
    EXPECT_FALSE(s[0].answer);
    EXPECT_TRUE(s[1].answer);
    EXPECT_FALSE(s[2].answer);
    // Member 0 goes on until it has done as much as the answer took (it
    // would win a tie), whatever the timing. Member 2 does not wait: it
    // stops once it has done 4 (with 5 it would lose the tie) and learns of
    // the answer, or ends first.
    EXPECT_EQ(s[0].stopped_at, 5);
    EXPECT_TRUE(s[2].stopped_at == -1 || s[2].stopped_at >= 4) << s[2].stopped_at;
  }
}

TEST(PortfolioGate, ATieGoesToTheLowerMember) {
  for (int repeat = 0; repeat < 20; ++repeat) {
    const auto s = run_scripts({{0, 0, 100}, {1, 7, 0}, {2, 7, 0}});
    EXPECT_TRUE(s[1].answer);
    EXPECT_FALSE(s[2].answer);
    EXPECT_EQ(s[0].stopped_at, 7);
  }
}

TEST(PortfolioGate, MembersThatEndDoNotHoldTheOthersUp) {
  // Member 0 gives up after 3 units; member 1's plan with 40 is the answer.
  const auto s = run_scripts({{0, 0, 3}, {1, 40, 0}});
  EXPECT_TRUE(s[1].answer);
  EXPECT_EQ(s[0].stopped_at, -1);
}

TEST(PortfolioGate, AStopWhileWaitingEndsTheWait) {
  PortfolioGate gate(2);
  // Member 1 never comes: member 0 waits at its second unit until told to stop.
  ASSERT_TRUE(gate.proceed(0, 0, never()));
  std::atomic<int> polls{0};
  EXPECT_FALSE(gate.proceed(0, 1, [&polls] { return ++polls > 3; }));
  EXPECT_GT(polls.load(), 3);
  // At the deadline a plan found is the answer, even if not yet proven the first.
  EXPECT_TRUE(gate.solved(0, 2, [] { return true; }));
  EXPECT_EQ(gate.winner(), 0);
  EXPECT_TRUE(gate.abort_flag(1)->load());
  EXPECT_FALSE(gate.abort_flag(0)->load());
}

// The portfolio's plan is the plan of the member that, searched alone with
// its seed, needs the least work (low-level plus conflict-tree expansions;
// ties: the lower member), path for path. Focal mode without the
// improvement phase, so that the counts are the search's alone (exact mode
// adds the certificate's, the improvement phase its own).
TEST(CbsMpPortfolio, ThePlanIsTheMemberWithTheLeastWorkSearchedAlone) {
  Scenario sc = io::load_scenario(example("two-arms.yaml"));
  sc.planner.mode = PlannerMode::kFocal;
  sc.planner.suboptimality = 1.2;
  sc.planner.improve_rounds = 0;
  int answers_not_member_0 = 0;
  for (int members : {2, 3}) {
    for (uint64_t seed = 1; seed <= 6; ++seed) {
      int best = -1;
      long best_work = 0, best_nodes = 0;
      std::vector<Plan> alone;
      for (int m = 0; m < members; ++m) {
        Scenario one = sc;
        one.planner.seed = portfolio_seed(seed, m);
        CbsMpStats st;
        alone.push_back(plan_cbs_mp(one, nullptr, &st));
        ASSERT_EQ(alone.back().status, Status::kSolved) << "seed " << seed << " member " << m;
        const long work = st.low_level_expansions + st.ct_expanded;
        if (best < 0 || work < best_work) {
          best = m;
          best_work = work;
          best_nodes = st.ct_expanded;
        }
      }
      Scenario pf = sc;
      pf.planner.seed = seed;
      pf.planner.portfolio = members;
      // Members plan on one thread each, whatever planner.threads says.
      pf.planner.threads = members == 3 ? 2 : 1;
      CbsMpStats st;
      const Plan plan = plan_cbs_mp(pf, nullptr, &st);
      expect_valid(pf, plan);
      EXPECT_EQ(st.portfolio_member, best) << "seed " << seed << ", " << members << " members";
      // The plan says whose it is, in its JSON too; a plan searched alone does not.
      EXPECT_EQ(io::plan_from_json(io::plan_to_json(plan)).stats.portfolio_member, best);
      EXPECT_EQ(alone.front().stats.portfolio_member, -1);
      EXPECT_EQ(st.ct_expanded, best_nodes);
      EXPECT_EQ(st.low_level_expansions + st.ct_expanded, best_work);
      test::expect_same_paths(plan, alone[static_cast<size_t>(best)]);
      EXPECT_EQ(plan.cost, alone[static_cast<size_t>(best)].cost);
      if (best != 0) ++answers_not_member_0;
    }
  }
  // Else the comparison would only show member 0's plan.
  EXPECT_GT(answers_not_member_0, 0);
}

// Member 0 plans on the request's roadmaps (the daemon's, which it keeps):
// whoever wins, they end the same on every run, edge for edge, and the plan
// is the same.
TEST(CbsMpPortfolio, TheRequestsRoadmapsEndTheSameOnEveryRun) {
  Scenario sc = io::load_scenario(example("two-arms.yaml"));
  sc.planner.mode = PlannerMode::kFocal;
  sc.planner.suboptimality = 1.2;
  sc.planner.lazy_edges = true;
  sc.planner.portfolio = 2;
  int answers_not_member_0 = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    sc.planner.seed = seed;
    std::vector<uint64_t> first;
    Plan first_plan;
    for (int run = 0; run < 4; ++run) {
      RoadmapSet set(sc.workspace);
      PlanContext context;
      context.roadmaps = &set;
      CbsMpStats st;
      const Plan plan = plan_cbs_mp(sc, context, &st);
      expect_valid(sc, plan);
      if (run == 0 && st.portfolio_member != 0) ++answers_not_member_0;
      std::vector<uint64_t> prints;
      for (const auto& [key, prm] : set.roadmaps()) prints.push_back(roadmap_fingerprint(*prm));
      if (run == 0) {
        first = prints;
        first_plan = plan;
        continue;
      }
      EXPECT_EQ(prints, first) << "seed " << seed << " run " << run;
      test::expect_same_paths(plan, first_plan);
    }
  }
  // Else member 0 only ran to its own plan's end.
  EXPECT_GT(answers_not_member_0, 0);
}

TEST(CbsMpPortfolio, MembersOutOfRangeAreAnInvalidOption) {
  Scenario sc = io::load_scenario(example("two-arms.yaml"));
  for (int members : {0, -1, kMaxPlannerThreads + 1}) {
    sc.planner.portfolio = members;
    const auto err = Team::check_request(sc);
    ASSERT_TRUE(err.has_value()) << members;
    EXPECT_EQ(err->code, "invalid_option");
    EXPECT_NE(err->message.find("planner.experimental.portfolio"), std::string::npos) << err->message;
  }
}

}  // namespace
}  // namespace mrmp
