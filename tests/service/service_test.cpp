// Integration tests of the planning service: real mrmpd processes, real
// client processes (the mrmp CLI) and this process as a DDS participant, over
// loopback Cyclone DDS (deploy/cyclonedds-loopback.xml). Each test gets its
// own domain id and discovery tag, so that tests run in parallel stay apart.
// Every plan goes through the independent validator.
#include <cmath>

#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/planner.h"
#include "mrmp/core/termination.h"
#include "mrmp/io/scenario_writer.h"
#include "service_util.h"

namespace mrmp {
namespace {

using namespace mrmp::test;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// (a) A team request with inline starts and goals is answered with plans
// that validate; the daemon reports its roadmaps afterwards.
TEST_F(Service, TeamRequestIsAnsweredWithValidPlans) {
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s)) << daemon->log();
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  const std::string id = team.submit(request_from(sc));
  std::set<int> states;
  auto status = team.wait(id, 90s, [&](const msg::RequestStatus& s) { states.insert(s.state); });
  ASSERT_TRUE(status) << daemon->log();
  ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED) << status->error_code << ": " << status->message;
  EXPECT_GT(status->roadmap_vertices, 0);
  auto plans = team.plans(*status, 10s);
  ASSERT_EQ(plans.size(), sc.agents.size());
  Plan plan = msg::assemble_plan(plans);
  expect_valid(sc, plan);
  EXPECT_NEAR(plan.cost, status->best_cost, 1e-9);
  auto servers = team.servers(3s);
  ASSERT_FALSE(servers.empty());
  bool roadmaps = false;
  for (int i = 0; i < 40 && !roadmaps; ++i) {
    for (const auto& s : team.servers(1s)) {
      for (const auto& w : s.workspaces) {
        if (w.name == sc.workspace.name && !w.roadmaps.empty()) roadmaps = true;
      }
    }
    if (!roadmaps) std::this_thread::sleep_for(100ms);
  }
  EXPECT_TRUE(roadmaps) << "server_status never listed the demo's roadmaps";
}

// A bundled example in ECBS mode, both focal bounds at w.
Scenario with_focal_bounds(const std::string& file, double w) {
  Scenario sc = io::load_scenario(example(file));
  sc.planner.set_focal(w);
  return sc;
}

// The focal bounds travel with the request: the daemon plans crossing-8 in
// ECBS mode and answers the plan that in-process planning with the same
// options and seed gives. So does improve_rounds: with the improvement phase
// off (-1 on the wire) the daemon answers the costlier plan that in-process
// planning without the phase gives.
TEST_F(Service, FocalBoundsReachThePlanner) {
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s)) << daemon->log();
  Scenario sc = with_focal_bounds("crossing-8.yaml", 1.1);
  const std::string id = team.submit(request_from(sc));
  auto status = team.wait(id, 90s);
  ASSERT_TRUE(status) << daemon->log();
  ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED) << status->error_code << ": " << status->message;
  Plan plan = msg::assemble_plan(team.plans(*status, 10s));
  expect_valid(sc, plan);
  const Plan local = plan_team(sc);
  ASSERT_EQ(local.status, Status::kSolved);
  expect_same_plan(local, plan);
  Scenario off = sc;
  off.planner.improve_rounds = 0;
  const Plan local_off = plan_team(off);
  ASSERT_EQ(local_off.status, Status::kSolved);
  // On this seed the phase shortens a path: the two plans tell the field apart.
  ASSERT_GT(local_off.cost, local.cost + 1e-9);
  const msg::TeamRequest off_request = request_from(off);
  ASSERT_TRUE(off_request.options.find("focal.improve_rounds"));
  ASSERT_EQ(*off_request.options.find("focal.improve_rounds"), "0");
  auto off_status = team.wait(team.submit(off_request), 90s);
  ASSERT_TRUE(off_status) << daemon->log();
  ASSERT_EQ(off_status->state, mrmp_msg_STATE_SOLVED) << off_status->error_code;
  Plan plan_off = msg::assemble_plan(team.plans(*off_status, 10s));
  expect_valid(off, plan_off);
  expect_same_plan(local_off, plan_off);
  sc.planner.mode = PlannerMode::kExact;
  sc.planner.suboptimality = 1.0;
  sc.planner.low_level_suboptimality = 1.0;
  const Plan exact = plan_team(sc);
  ASSERT_EQ(exact.status, Status::kSolved);
  EXPECT_GE(plan.cost, exact.lower_bound - 1e-9);
}

// split_interval travels with the request too: on crossing-16 (ECBS 1.02 /
// 1.02) one-step splits give another plan than the default's ten, and the
// daemon answers the one that in-process planning with one step gives.
TEST_F(Service, SplitIntervalReachesThePlanner) {
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s)) << daemon->log();
  Scenario sc = with_focal_bounds("crossing-16.yaml", 1.02);
  const Plan local_default = plan_team(sc);
  ASSERT_EQ(local_default.status, Status::kSolved);
  sc.planner.split_interval = 1;
  const Plan local = plan_team(sc);
  ASSERT_EQ(local.status, Status::kSolved);
  // On this seed the interval changes the plan: the two tell the field apart.
  ASSERT_GT(std::abs(local.cost - local_default.cost), 1e-9);
  const msg::TeamRequest request = request_from(sc);
  ASSERT_TRUE(request.options.find("experimental.split_interval"));
  ASSERT_EQ(*request.options.find("experimental.split_interval"), "1");
  expect_answer_is(team, *daemon, request, sc, local);
}

// planner.experimental.portfolio is the workspace's setting, not the request's (as
// threads): a daemon whose workspace asks for two members answers the plan
// that in-process planning with two members gives, on this seed member 1's,
// which differs from the one-member search's.
TEST_F(Service, WorkspacePortfolioReachesThePlanner) {
  Scenario sc = io::load_scenario(example("two-arms.yaml"));
  sc.planner.set_focal(1.2, 1.0);
  sc.planner.seed = 2;
  sc.planner.portfolio = 2;
  CbsMpStats stats;
  const Plan local = plan_cbs_mp(sc, nullptr, &stats);
  ASSERT_EQ(local.status, Status::kSolved);
  ASSERT_EQ(stats.portfolio_member, 1);
  Scenario one = sc;
  one.planner.portfolio = 1;
  const Plan alone = plan_team(one);
  ASSERT_EQ(alone.status, Status::kSolved);
  ASSERT_GT(std::abs(alone.cost - local.cost), 1e-9);  // the two plans tell the setting apart
  const std::string workspace = (dir_ / "two-arms-portfolio.yaml").string();
  io::save_scenario(sc, workspace);
  auto daemon = start_daemon({"--workspace", workspace}, false);
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s)) << daemon->log();
  expect_answer_is(team, *daemon, request_from(sc), sc, local);
}

// (b) Three robot-client processes publish goals with one team_id; a team
// request names it; each robot receives its own plan, and together they validate.
TEST_F(Service, RobotsPublishGoalsAndReceiveTheirOwnPlans) {
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s)) << daemon->log();
  Scenario sc = io::load_scenario(example("demo.yaml"));
  sc.agents.resize(3);  // two shuttles and the AGV
  std::vector<std::unique_ptr<Process>> robots;
  for (const Agent& a : sc.agents) {
    std::vector<std::string> args = {"--log-level",  // for its "goal published" line
                                     "info",        "robot",
                                     "--workspace", sc.workspace.name,
                                     "--id",        a.id,
                                     "--model",     a.model,
                                     "--team",      "t-1",
                                     "--timeout",   "90",
                                     "--out",       (dir_ / (a.id + ".json")).string(),
                                     "--start"};
    for (Eigen::Index i = 0; i < a.start.size(); ++i) args.push_back(std::to_string(a.start[i]));
    args.push_back("--goal");
    for (Eigen::Index i = 0; i < a.goal.size(); ++i) args.push_back(std::to_string(a.goal[i]));
    robots.push_back(cli_async(args, a.id + ".log"));
  }
  // Name the team only once every robot has published its goal (and the
  // daemon has had a moment to take it): a request that found only some of
  // them would be planned and answered, and those robots, which exit on their
  // first plan, would keep a plan that the later full request replaced.
  const auto published_by = Clock::now() + 20s;
  auto all_published = [&] {
    return std::all_of(robots.begin(), robots.end(), [](const auto& r) {
      return r->log().find("goal published") != std::string::npos;
    });
  };
  while (!all_published() && Clock::now() < published_by) std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(all_published()) << "a robot did not publish its goal";
  std::this_thread::sleep_for(500ms);
  const auto end = Clock::now() + 20s;
  std::optional<msg::RequestStatus> status;
  while (Clock::now() < end) {
    std::this_thread::sleep_for(500ms);
    msg::TeamRequest r;
    r.workspace = sc.workspace.name;
    r.team_id = "t-1";
    r.options.set("time_limit", 60);
    r.options.set("seed", 1);
    status = team.wait(team.submit(r), 90s);
    ASSERT_TRUE(status);
    if (status->state == mrmp_msg_STATE_SOLVED && status->robots.size() == 3) break;
  }
  ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED) << daemon->log();
  ASSERT_EQ(status->robots.size(), 3u) << "not every robot's goal arrived in time";
  Plan plan;
  for (size_t i = 0; i < robots.size(); ++i) {
    ASSERT_EQ(robots[i]->wait_for(60s), 0) << robots[i]->log();
    Plan one = io::load_plan((dir_ / (sc.agents[i].id + ".json")).string());
    ASSERT_EQ(one.agents.size(), 1u);
    EXPECT_EQ(one.agents[0].id, sc.agents[i].id);  // its own plan, no other robot's
    if (i == 0) {
      plan = one;
    } else {
      plan.agents.push_back(one.agents[0]);
    }
  }
  // The plans were published in one request in robot-id order; match the scenario's order.
  expect_valid(sc, plan);
}

// (c) A subscriber that joins after the plan was published still receives it.
TEST_F(Service, LateJoiningRobotReceivesItsLatestPlan) {
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  const std::string id = team.submit(request_from(sc));
  auto status = team.wait(id, 90s);
  ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED);
  // A separate process, started only now.
  std::string out;
  ASSERT_EQ(cli({"robot", "--workspace", sc.workspace.name, "--id", "agv-1", "--no-goal",
                 "--timeout", "10", "--out", (dir_ / "late.json").string()},
                &out),
            0)
      << out;
  EXPECT_NE(out.find(id), std::string::npos) << out;
  Plan late = io::load_plan((dir_ / "late.json").string());
  ASSERT_EQ(late.agents.size(), 1u);
  EXPECT_EQ(late.agents[0].id, "agv-1");
  // And an in-process subscriber created now too.
  client::RobotClient robot(sc.workspace.name, "drone-1");
  auto plan = robot.wait_for_plan(10s);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->request_id, id);
  EXPECT_FALSE(plan->waypoints.empty());
}

// (d) Bad requests each get the right typed status; the daemon then still
// answers a good request.
TEST_F(Service, BadRequestsGetTypedStatusesAndTheDaemonKeepsServing) {
  auto daemon = start_daemon({"--max-agents", "16"});
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  const msg::TeamRequest good = request_from(sc, 30);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::string what;
    msg::TeamRequest request;
    std::string code;
    std::string agent;
  };
  std::vector<Case> cases;
  auto add = [&](std::string what, std::string code, std::string agent, auto mutate) {
    msg::TeamRequest r = good;
    mutate(r);
    cases.push_back({std::move(what), std::move(r), std::move(code), std::move(agent)});
  };
  add("unknown workspace", "unknown_workspace", "", [](auto& r) { r.workspace = "nowhere"; });
  add("unknown robot", "unknown_robot", "ghost", [](auto& r) {
    msg::AgentSpec a;
    a.id = "ghost";
    a.use_robot_goal = true;
    r.agents.push_back(a);
  });
  add("unknown model", "unknown_model", "agv-1", [](auto& r) { r.agents[2].model = "tank"; });
  add("wrong dimension", "wrong_dimension", "agv-1",
      [](auto& r) { r.agents[2].start = Config::Zero(2); });
  add("NaN start", "non_finite", "shuttle-1", [&](auto& r) { r.agents[0].start[0] = nan; });
  add("NaN goal", "non_finite", "drone-1", [&](auto& r) { r.agents[3].goal[2] = nan; });
  add("start in collision", "start_collision", "shuttle-1",
      [](auto& r) { r.agents[0].start = r.agents[2].start.head(2); });
  add("goal outside the bounds", "invalid_goal", "shuttle-2",
      [](auto& r) { r.agents[1].goal[0] = 500.0; });
  add("duplicate robot", "duplicate_agent", "shuttle-1",
      [](auto& r) { r.agents[1].id = r.agents[0].id; });
  add("empty team", "empty_team", "", [](auto& r) { r.agents.clear(); });
  add("team over the limit", "team_too_large", "", [](auto& r) {
    for (int i = 0; i < 20; ++i) {
      msg::AgentSpec a = r.agents[0];
      a.id = "extra-" + std::to_string(i);
      r.agents.push_back(a);
    }
  });
  add("time limit 0", "invalid_time_limit", "", [](auto& r) { r.options.set("time_limit", 0); });
  add("negative time limit", "invalid_time_limit", "",
      [](auto& r) { r.options.set("time_limit", -5); });
  // In focal mode, so that each is refused for its value, not its mode.
  auto focal = [](auto set) {
    return [set](auto& r) {
      r.options.set("mode", "focal");
      set(r);
    };
  };
  add("focal bound below 1", "invalid_option", "",
      focal([](auto& r) { r.options.set("focal.suboptimality", 0.5); }));
  add("NaN low-level focal bound", "invalid_option", "",
      focal([](auto& r) { r.options.set("focal.low_level_suboptimality", std::nan("")); }));
  add("low-level bound above the bound", "invalid_option", "", focal([](auto& r) {
        r.options.set("focal.suboptimality", 1.2);
        r.options.set("focal.low_level_suboptimality", 1.5);
      }));
  add("negative improvement rounds", "invalid_option", "",
      focal([](auto& r) { r.options.set("focal.improve_rounds", -2); }));
  add("negative split interval", "invalid_option", "",
      focal([](auto& r) { r.options.set("experimental.split_interval", -1); }));
  add("split interval over the bound", "invalid_option", "",
      focal([](auto& r) { r.options.set("experimental.split_interval", kMaxSplitInterval + 1); }));
  add("a focal option in exact mode", "invalid_option", "",
      [](auto& r) { r.options.set("focal.suboptimality", 1.2); });
  add("an unknown option", "invalid_option", "",
      [](auto& r) { r.options.set("max_iterations", 10); });
  add("an option of the old flat format", "invalid_option", "",
      [](auto& r) { r.options.set("suboptimality", 1.2); });
  add("an unknown mode", "invalid_option", "", [](auto& r) { r.options.set("mode", "fast"); });
  add("a seed other than the workspace's", "roadmap_settings_mismatch", "",
      [](auto& r) { r.options.set("seed", 99); });
  add("neighbors other than the workspace's", "roadmap_settings_mismatch", "",
      [](auto& r) { r.options.set("roadmap.neighbors", 3); });
  add("unknown algorithm", "unknown_algorithm", "",
      [](auto& r) { r.options.set("algorithm", "rrt"); });
  add("unknown objective", "unknown_objective", "",
      [](auto& r) { r.options.set("objective", "speed"); });
  add("unknown team", "unknown_team", "", [](auto& r) {
    r.agents.clear();
    r.team_id = "no-such-team";
  });
  add("goal in an obstacle", "goal_in_collision", "shuttle-1",
      [](auto& r) { r.agents[0].goal = Eigen::Vector2d(5.0, 4.0); });
  ASSERT_GE(cases.size(), 12u);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    auto status = team.wait(team.submit(c.request), 30s);
    ASSERT_TRUE(status) << "no final status";
    EXPECT_EQ(status->state, mrmp_msg_STATE_FAILED);
    EXPECT_EQ(status->error_code, c.code) << status->message;
    EXPECT_EQ(status->status, c.code == "goal_in_collision" ? mrmp_msg_STATUS_INFEASIBLE
                                                            : mrmp_msg_STATUS_INVALID_REQUEST);
    EXPECT_FALSE(status->message.empty());
    if (!c.agent.empty()) {
      EXPECT_EQ(status->agent, c.agent) << status->message;
    }
  }
  ASSERT_TRUE(daemon->running()) << daemon->log();
  auto status = team.wait(team.submit(good), 90s);
  ASSERT_TRUE(status);
  ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED) << status->message;
  expect_valid(sc, msg::assemble_plan(team.plans(*status, 10s)));
  // The log names each rejection with its code.
  const std::string log = daemon->log();
  EXPECT_NE(log.find("unknown_workspace"), std::string::npos);
  EXPECT_NE(log.find("invalid_time_limit"), std::string::npos);
}

// A request long enough to cancel or time out: CompositePRM on the
// 16-robot crossing (it does not solve it within minutes).
msg::TeamRequest long_request(double time_limit) {
  msg::TeamRequest r = msg::team_request_for(io::load_scenario(example("crossing-16.yaml")));
  r.options.set("algorithm", "composite-prm");
  r.options.set("time_limit", time_limit);
  return r;
}

// Longer than any wait below: a request with it ends only when cancelled.
constexpr double kUntilCancelled = 3000;

// How long a test waits for something that follows in well under a second on
// an idle machine (a state change, a cancel taking effect, a final status):
// a bound against hanging, not a measurement, so a busy or slow machine only
// makes the test slower, never failing.
constexpr auto kPatience = 60s;

// (e) Cancel stops a long request: the final status is cancelled, long before
// its time limit could end it.
TEST_F(Service, CancelStopsALongRequest) {
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  const std::string id = team.submit(long_request(kUntilCancelled));
  ASSERT_TRUE(wait_for_state(team, id, mrmp_msg_STATE_PLANNING, kPatience))
      << "the request never started planning\n"
      << daemon->log();
  team.cancel(id);
  auto status = team.wait(id, kPatience);
  ASSERT_TRUE(status) << "no final status after the cancel\n" << daemon->log();
  EXPECT_EQ(status->state, mrmp_msg_STATE_CANCELLED);
  EXPECT_EQ(status->status, mrmp_msg_STATUS_CANCELLED);
  // The cancel, not the deadline, ended it (the wait is far below the limit).
  EXPECT_LT(status->elapsed_s, kUntilCancelled);
  EXPECT_NE(daemon->log().find("cancel of " + id + " (running)"), std::string::npos)
      << daemon->log();
  EXPECT_TRUE(daemon->running());
}

// (f) A deadline gives `timeout`, and not before the deadline.
TEST_F(Service, DeadlineGivesTimeout) {
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  constexpr double kLimit = 1.5;
  // The planner's deadline: the limit, times MRMP_TEST_TIME_SCALE when a run
  // shows that outcomes do not depend on the planner's speed.
  const double deadline = kLimit * Termination::time_scale();
  // The deadline plus patience: only a deadline that is not enforced fails.
  const auto bound = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::duration<double>(deadline) + kPatience);
  auto status = team.wait(team.submit(long_request(kLimit)), bound);
  ASSERT_TRUE(status) << "no final status\n" << daemon->log();
  EXPECT_EQ(status->state, mrmp_msg_STATE_FAILED);
  EXPECT_EQ(status->status, mrmp_msg_STATUS_TIMEOUT) << status->error_code;
  // The daemon counts from the request's arrival, before the planner's
  // deadline starts: it cannot end sooner.
  EXPECT_GE(status->elapsed_s, deadline);
  EXPECT_TRUE(daemon->running());
}

// (g) SIGTERM during planning: a clean exit and a final status.
TEST_F(Service, SigtermDuringPlanningExitsCleanlyWithAFinalStatus) {
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  const std::string running = team.submit(long_request(kUntilCancelled));
  const std::string queued1 = team.submit(long_request(kUntilCancelled));
  const std::string queued2 = team.submit(long_request(kUntilCancelled));
  const std::string queued3 = team.submit(long_request(kUntilCancelled));
  ASSERT_TRUE(wait_for_state(team, running, mrmp_msg_STATE_PLANNING, kPatience)) << daemon->log();
  // Every request taken (queued or planning, two workers) before the signal:
  // one still in transit would be dropped with the daemon's endpoints.
  for (const std::string& id : {queued1, queued2, queued3}) {
    ASSERT_TRUE(wait_for_status(
        team, id,
        [](const msg::RequestStatus& s) {
          return s.state == mrmp_msg_STATE_QUEUED || s.state == mrmp_msg_STATE_PLANNING;
        },
        kPatience))
        << id << "\n"
        << daemon->log();
  }
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_for(kPatience), 0) << daemon->log();
  for (const std::string& id : {running, queued1, queued2, queued3}) {
    auto status = team.wait(id, 10s);  // published before the daemon exited
    ASSERT_TRUE(status) << id << " got no final status\n" << daemon->log();
    EXPECT_EQ(status->state, mrmp_msg_STATE_CANCELLED) << id;
  }
  EXPECT_NE(daemon->log().find("stopped after"), std::string::npos);
}

// (h) Overload, forced: one worker and a queue of one, the worker held by a
// request that runs until cancelled. Of 20 concurrent requests from four
// participants exactly one takes the free queue slot and 19 get `busy`; none is
// lost; once the long request is cancelled the queued one is planned.
TEST_F(Service, ConcurrentRequestsGetAPlanOrBusyAndNoneIsLost) {
  auto daemon = start_daemon({"--queue", "1", "--workers", "1"});
  client::TeamClient owner;
  ASSERT_TRUE(owner.wait_for_server(10s));
  const std::string running = owner.submit(long_request(kUntilCancelled));
  ASSERT_TRUE(wait_for_state(owner, running, mrmp_msg_STATE_PLANNING, kPatience)) << daemon->log();

  const Scenario sc = io::load_scenario(example("demo.yaml"));
  Scenario two = sc;
  two.agents.resize(2);  // the two shuttles: a small request
  const msg::TeamRequest r = request_from(two, 60);
  std::vector<std::unique_ptr<client::TeamClient>> clients;
  for (int c = 0; c < 4; ++c) clients.push_back(std::make_unique<client::TeamClient>());
  std::vector<std::pair<int, std::string>> ids;
  std::vector<std::thread> senders;
  std::mutex m;
  for (int c = 0; c < 4; ++c) {
    senders.emplace_back([&, c] {
      for (int k = 0; k < 5; ++k) {
        msg::TeamRequest q = r;
        q.options.set("time_limit", 60 + c * 5 + k);  // twenty different requests
        const std::string id = clients[c]->submit(q);
        std::lock_guard<std::mutex> lock(m);
        ids.emplace_back(c, id);
      }
    });
  }
  for (auto& t : senders) t.join();
  ASSERT_EQ(ids.size(), 20u);
  // Each is either queued (it stays so while the worker is held) or final.
  std::vector<std::pair<int, std::string>> queued;
  int busy = 0;
  for (const auto& [c, id] : ids) {
    if (wait_for_state(*clients[c], id, mrmp_msg_STATE_QUEUED, kPatience)) {
      queued.emplace_back(c, id);
      continue;
    }
    auto status = clients[c]->wait(id, 1s);  // final already, or lost
    ASSERT_TRUE(status) << id << " was lost";
    EXPECT_EQ(status->state, mrmp_msg_STATE_FAILED) << id;
    EXPECT_EQ(status->status, mrmp_msg_STATUS_BUSY) << status->error_code;
    EXPECT_EQ(status->error_code, "busy");
    if (status->status == mrmp_msg_STATUS_BUSY) ++busy;
  }
  EXPECT_EQ(busy, 19);
  ASSERT_EQ(queued.size(), 1u);
  // The long request was not disturbed: it runs until cancelled, then the
  // queued one is planned.
  owner.cancel(running);
  auto cancelled = owner.wait(running, kPatience);
  ASSERT_TRUE(cancelled) << daemon->log();
  EXPECT_EQ(cancelled->state, mrmp_msg_STATE_CANCELLED);
  const auto& [c, id] = queued.front();
  auto status = clients[c]->wait(id, 120s);
  ASSERT_TRUE(status) << id << " was lost\n" << daemon->log();
  ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED) << status->error_code;
  expect_valid(two, msg::assemble_plan(clients[c]->plans(*status, 10s)));
}

// Started with no workspace, the daemon serves; `mrmp plan` publishes the
// workspace first, then plans through the daemon; the plan JSON validates.
TEST_F(Service, DaemonWithoutWorkspacesGetsOneFromTheCli) {
  auto daemon = start_daemon({}, false);
  std::string out;
  ASSERT_EQ(cli({"health", "--timeout", "10"}, &out), 0) << out;
  const std::string plan_file = (dir_ / "plan.json").string();
  ASSERT_EQ(
      cli({"plan", example("heterogeneous.yaml"), "--out", plan_file, "--server-timeout", "10"},
          &out),
      0)
      << out << daemon->log();
  const Scenario sc = io::load_scenario(example("heterogeneous.yaml"));
  expect_valid(sc, io::load_plan(plan_file));
  ASSERT_EQ(cli({"status"}, &out), 0);
  EXPECT_NE(out.find(sc.workspace.name), std::string::npos) << out;
  // And the standalone validator agrees.
  ASSERT_EQ(cli({"validate", example("heterogeneous.yaml"), plan_file}, &out), 0) << out;
}

// Auto mode: goals without a team_id that arrive within the batching window
// are planned together.
TEST_F(Service, GoalsWithoutTeamAreBatchedAndPlannedTogether) {
  auto daemon = start_daemon({"--batch-window", "1.0"});
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  Scenario sc = io::load_scenario(example("demo.yaml"));
  sc.agents.resize(2);
  std::vector<std::unique_ptr<client::RobotClient>> robots;
  for (const Agent& a : sc.agents) {
    robots.push_back(std::make_unique<client::RobotClient>(sc.workspace.name, a.id));
    ASSERT_TRUE(robots.back()->wait_for_daemon(10s));
  }
  for (size_t i = 0; i < robots.size(); ++i)
    robots[i]->publish_goal(sc.agents[i].model, sc.agents[i].start, sc.agents[i].goal);
  Plan plan;
  std::string request;
  for (size_t i = 0; i < robots.size(); ++i) {
    auto p = robots[i]->wait_for_plan(60s);
    ASSERT_TRUE(p) << daemon->log();
    ASSERT_EQ(p->status, mrmp_msg_STATUS_SOLVED);
    EXPECT_EQ(p->team.size(), 2u);
    if (i == 0) request = p->request_id;
    EXPECT_EQ(p->request_id, request);  // one request planned both
    plan.agents.push_back(AgentPath{p->robot, p->waypoints});
    plan.status = Status::kSolved;
    plan.time_step = p->time_step;
    plan.cost = p->team_cost;
    plan.lower_bound = p->lower_bound;
  }
  expect_valid(sc, plan);
}

}  // namespace
}  // namespace mrmp
