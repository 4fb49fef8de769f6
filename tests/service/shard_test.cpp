// Sharding (issue 28): daemons that own different workspaces on one domain,
// each reading only its workspaces' partitions (mrmp.ws.<name>), and one
// daemon's answer per request when two daemons answer the same one. Real
// mrmpd processes and the mrmp CLI over loopback DDS; a spy participant in
// every workspace partition and the default one records every plan and
// status sample, with the daemon that wrote it.
#include "service_util.h"

namespace mrmp {
namespace {

using namespace mrmp::test;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr const char* kDemo = "demo-warehouse";  // examples/demo.yaml
constexpr const char* kCrossing = "crossing-8";  // examples/crossing-8.yaml
constexpr const char* kUnowned = "crossing-16";  // examples/crossing-16.yaml

// Every plan and request status sample on the domain, in every partition.
class Spy {
 public:
  Spy()
      : in_({"", dds::kEveryWorkspacePartition}),
        status_topic_(p_, dds::request_status_qos()),
        plan_topic_(p_, dds::plan_qos()),
        sub_(p_, in_),
        status_(sub_, status_topic_, dds::Qos(dds::request_status_qos()).keep_all(100000, 10000)),
        plan_(sub_, plan_topic_, dds::Qos(dds::plan_qos()).keep_all(100000, 10000)) {}

  struct Sample {
    std::string request_id, server_id, workspace, robot;  // robot: plans only
    bool final = false;
    std::string error_code;
    uint32_t goal_sequence = 0;
  };

  // Takes what arrived; returns every sample so far.
  const std::vector<Sample>& statuses() {
    drain();
    return statuses_;
  }
  const std::vector<Sample>& plans() {
    drain();
    return plans_;
  }
  // Until the status and plan readers matched `writers` writers each.
  bool wait_matched(uint32_t writers, std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      if (status_.matched() >= writers && plan_.matched() >= writers) return true;
      std::this_thread::sleep_for(20ms);
    }
    return false;
  }

 private:
  void drain() {
    status_.take([&](const mrmp_msg_RequestStatus& m, const dds_sample_info_t&) {
      msg::RequestStatus s = msg::from_msg(m);
      statuses_.push_back(
          Sample{s.request_id, s.server_id, s.workspace, "", s.final(), s.error_code, 0});
    });
    plan_.take([&](const mrmp_msg_RobotPlan& m, const dds_sample_info_t&) {
      plans_.push_back(
          Sample{m.request_id, m.server_id, m.workspace, m.robot, true, "", m.goal_sequence});
    });
  }
  dds::Participant p_;
  std::vector<std::string> in_;
  dds::Topic<mrmp_msg_RequestStatus> status_topic_;
  dds::Topic<mrmp_msg_RobotPlan> plan_topic_;
  dds::Subscriber sub_;
  dds::Reader<mrmp_msg_RequestStatus> status_;
  dds::Reader<mrmp_msg_RobotPlan> plan_;
  std::vector<Sample> statuses_, plans_;
};

// Every status and plan sample of the `sent` requests came from their
// `owner`, each final status and each robot's plan once; no daemon wrote a
// sample of the workspace nobody owns.
void expect_answered_once_by_owner(
    Spy& spy, std::map<std::string, std::string> owner,
    const std::vector<std::pair<std::string, const Scenario*>>& sent) {
  std::this_thread::sleep_for(500ms);  // samples still on their way would show a second answer
  std::map<std::string, int> finals;
  std::map<std::pair<std::string, std::string>, int> plans;
  for (const Spy::Sample& s : spy.statuses()) {
    EXPECT_NE(s.workspace, kUnowned) << s.request_id << " answered by " << s.server_id;
    if (!owner.count(s.request_id)) continue;
    EXPECT_EQ(s.server_id, owner[s.request_id]) << s.request_id;
    if (s.final) ++finals[s.request_id];
  }
  for (const Spy::Sample& p : spy.plans()) {
    EXPECT_NE(p.workspace, kUnowned);
    if (!owner.count(p.request_id)) continue;
    EXPECT_EQ(p.server_id, owner[p.request_id]) << p.request_id << " " << p.robot;
    ++plans[{p.request_id, p.robot}];
  }
  for (const auto& [id, sc] : sent) {
    EXPECT_EQ(finals[id], 1) << id;
    for (const Agent& agent : sc->agents) EXPECT_EQ((plans[{id, agent.id}]), 1) << id;
  }
}

class Shards : public Service {
 protected:
  // A daemon with the three bundled workspace files and its own state dir;
  // `owns` empty: every workspace (the default).
  std::unique_ptr<Process> start_shard(const std::string& id, const std::string& owns,
                                       const std::vector<std::string>& files = {
                                           "demo.yaml", "crossing-8.yaml", "crossing-16.yaml"}) {
    std::vector<std::string> argv = {
        MRMPD,         "--state-dir", (dir_ / ("state-" + id)).string(), "--server-id", id,
        "--log-level", "debug"};
    for (const std::string& f : files) {
      argv.push_back("--workspace");
      argv.push_back(example(f));
    }
    if (!owns.empty()) {
      argv.push_back("--owns");
      argv.push_back(owns);
    }
    return std::make_unique<Process>(argv, (dir_ / (id + ".log")).string());
  }

  // Until `n` live daemons publish their status.
  static std::vector<msg::ServerStatus> wait_for_servers(client::TeamClient& team, size_t n) {
    std::vector<msg::ServerStatus> all;
    for (auto end = Clock::now() + 20s; Clock::now() < end;) {
      all = team.servers(2s);
      if (all.size() >= n) break;
      std::this_thread::sleep_for(50ms);
    }
    return all;
  }

  // The request, solved; its plans validate and every one is `owner`'s.
  static void expect_solved_by(client::TeamClient& team, const Scenario& sc, const std::string& id,
                               const std::string& owner) {
    auto status = team.wait(id, 90s);
    ASSERT_TRUE(status) << id;
    ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED)
        << status->error_code << ": " << status->message;
    EXPECT_EQ(status->server_id, owner);
    auto plans = team.plans(*status, 10s);
    ASSERT_EQ(plans.size(), sc.agents.size());
    for (const msg::RobotPlan& p : plans) EXPECT_EQ(p.server_id, owner) << p.robot;
    expect_valid(sc, msg::assemble_plan(plans));
  }
};

TEST(FirstAnswer, KeepsTheFirstServerOfEachKey) {
  client::FirstAnswer answers(2);
  EXPECT_TRUE(answers.accept("req-1", "mrmpd-a"));
  EXPECT_TRUE(answers.accept("req-1", "mrmpd-a"));   // the same daemon again
  EXPECT_FALSE(answers.accept("req-1", "mrmpd-b"));  // another daemon's answer
  EXPECT_EQ(answers.server_of("req-1"), "mrmpd-a");
  EXPECT_TRUE(answers.accept("req-2", "mrmpd-b"));
  EXPECT_FALSE(answers.accept("req-2", "mrmpd-a"));
  // Past its capacity the oldest key is forgotten: req-1 is open again.
  EXPECT_TRUE(answers.accept("req-3", "mrmpd-a"));
  EXPECT_EQ(answers.server_of("req-1"), "");
  EXPECT_TRUE(answers.accept("req-1", "mrmpd-b"));
  EXPECT_EQ(answers.server_of("req-2"), "");
  EXPECT_EQ(answers.server_of("req-3"), "mrmpd-a");
}

TEST(Partitions, WorkspaceNamesThatCannotNameAPartitionAreRefused) {
  EXPECT_EQ(dds::workspace_partition("demo-warehouse"), "mrmp.ws.demo-warehouse");
  for (const std::string& bad :
       std::vector<std::string>{"", "ws*", "w?", "[ab]", "a\\b", std::string(65, 'w')}) {
    SCOPED_TRACE(bad);
    EXPECT_TRUE(dds::partition_problem(bad).has_value());
    try {
      dds::workspace_partition(bad);
      ADD_FAILURE() << "no PartitionError";
    } catch (const dds::PartitionError& e) {
      EXPECT_STREQ(e.code(), "invalid_identifier");
    }
  }
  EXPECT_EQ(dds::owned_partitions({}), std::vector<std::string>{"mrmp.ws.*"});
  EXPECT_THROW(client::RobotClient("ws*", "r"), dds::PartitionError);
}

// Two shards: each request is answered once, by the owner of its workspace;
// a workspace nobody owns gets unknown_workspace from the CLI.
TEST_F(Shards, EachRequestIsAnsweredOnceByTheOwnerOfItsWorkspace) {
  Spy spy;
  auto a = start_shard("shard-a", kDemo);
  auto b = start_shard("shard-b", kCrossing);
  client::TeamClient team;
  auto servers = wait_for_servers(team, 2);
  ASSERT_EQ(servers.size(), 2u) << a->log() << b->log();
  for (const msg::ServerStatus& s : servers) {
    const std::string owned = s.server_id == "shard-a" ? kDemo : kCrossing;
    EXPECT_EQ(s.owns, std::vector<std::string>{owned}) << s.server_id;
    // Of the three workspace files each serves the one it owns.
    ASSERT_EQ(s.workspaces.size(), 1u) << s.server_id;
    EXPECT_EQ(s.workspaces[0].name, owned);
  }
  std::string out;
  ASSERT_EQ(cli({"status"}, &out), 0) << out;
  EXPECT_NE(out.find("server shard-a"), std::string::npos) << out;
  EXPECT_NE(out.find("owns demo-warehouse"), std::string::npos) << out;
  EXPECT_NE(out.find("owns crossing-8"), std::string::npos) << out;
  // Each shard's plan writer, and its workspace's and global status writers.
  ASSERT_TRUE(spy.wait_matched(2, 10s));

  // Robots that listen in their workspace's partition.
  const Scenario demo = io::load_scenario(example("demo.yaml"));
  const Scenario crossing = io::load_scenario(example("crossing-8.yaml"));
  client::RobotClient demo_robot(kDemo, demo.agents[0].id);
  client::RobotClient crossing_robot(kCrossing, crossing.agents[0].id);
  std::map<std::string, std::string> owner;  // request id -> the daemon that must answer
  std::vector<std::pair<std::string, const Scenario*>> sent;
  for (int round = 0; round < 2; ++round) {  // the second: a repeat, from the plan memo
    for (const Scenario* sc : {&demo, &crossing}) {
      const std::string id = team.submit(request_from(*sc));
      owner[id] = sc == &demo ? "shard-a" : "shard-b";
      sent.emplace_back(id, sc);
    }
  }
  for (const auto& [id, sc] : sent) expect_solved_by(team, *sc, id, owner[id]);
  auto demo_plan = demo_robot.wait_for_plan(10s);
  ASSERT_TRUE(demo_plan);
  EXPECT_EQ(demo_plan->server_id, "shard-a");
  auto crossing_plan = crossing_robot.wait_for_plan(10s);
  ASSERT_TRUE(crossing_plan);
  EXPECT_EQ(crossing_plan->server_id, "shard-b");

  // Through the CLI: an owned workspace is planned by its owner...
  const std::string plan_file = (dir_ / "crossing.plan.json").string();
  ASSERT_EQ(cli({"plan", example("crossing-8.yaml"), "--out", plan_file, "--no-progress"}, &out), 0)
      << out;
  ASSERT_EQ(cli({"validate", example("crossing-8.yaml"), plan_file}, &out), 0) << out;
  // ...and one nobody owns gets unknown_workspace once no daemon answered in
  // its partition for the owner timeout (exit 2, as the daemon's own answer).
  const auto asked = Clock::now();
  EXPECT_EQ(cli({"plan", example("crossing-16.yaml"), "--owner-timeout", "2", "--no-progress"},
                &out, 60s),
            2)
      << out;
  const double waited = std::chrono::duration<double>(Clock::now() - asked).count();
  EXPECT_NE(out.find("unknown_workspace"), std::string::npos) << out;
  EXPECT_NE(out.find("no daemon owns workspace 'crossing-16'"), std::string::npos) << out;
  EXPECT_GE(waited, 2.0);
  EXPECT_LT(waited, 30.0);
  std::string apply_out;
  EXPECT_EQ(
      cli({"workspace", "apply", example("crossing-16.yaml"), "--owner-timeout", "1"}, &apply_out),
      2)
      << apply_out;
  EXPECT_NE(apply_out.find("unknown_workspace"), std::string::npos) << apply_out;

  expect_answered_once_by_owner(spy, owner, sent);
  EXPECT_TRUE(a->running());
  EXPECT_TRUE(b->running());
}

// A sample written in an owned workspace's partition that names another
// workspace is refused with a typed error by the shard that got it (in the
// default partition); the owner of the other workspace never sees it; both
// keep serving. A bad --owns keeps a daemon from starting.
TEST_F(Shards, AMisroutedRequestIsRefusedAndBadOwnsListsStopTheDaemon) {
  auto a = start_shard("shard-a", kDemo);
  auto b = start_shard("shard-b", kCrossing);
  client::TeamClient team;
  ASSERT_EQ(wait_for_servers(team, 2).size(), 2u) << a->log() << b->log();
  const Scenario crossing = io::load_scenario(example("crossing-8.yaml"));
  msg::TeamRequest r = request_from(crossing);
  r.request_id = "misrouted-1";
  r.client_id = "raw";
  auto m = msg::to_msg(r);
  dds::Topic<mrmp_msg_TeamRequest> topic(team.participant(), dds::team_request_qos());
  dds::Publisher in_demo(team.participant(), {dds::workspace_partition(kDemo)});
  dds::Writer<mrmp_msg_TeamRequest> writer(in_demo, topic, dds::team_request_qos());
  for (auto end = Clock::now() + 10s; writer.matched() == 0 && Clock::now() < end;)
    std::this_thread::sleep_for(10ms);
  ASSERT_EQ(writer.matched(), 1u);  // shard-a only: shard-b reads mrmp.ws.crossing-8
  writer.write(m.get());
  auto status = team.wait("misrouted-1", 20s);
  ASSERT_TRUE(status) << a->log();
  EXPECT_EQ(status->server_id, "shard-a");
  EXPECT_EQ(status->state, mrmp_msg_STATE_FAILED);
  EXPECT_EQ(status->error_code, "unknown_workspace") << status->message;
  EXPECT_EQ(b->log().find("misrouted-1"), std::string::npos) << b->log();
  // Both still serve their own workspace.
  expect_solved_by(team, crossing, team.submit(request_from(crossing)), "shard-b");
  const Scenario demo = io::load_scenario(example("demo.yaml"));
  expect_solved_by(team, demo, team.submit(request_from(demo)), "shard-a");

  for (const std::string& bad : std::vector<std::string>{"ws*", "*,demo-warehouse", "../x"}) {
    SCOPED_TRACE(bad);
    auto d = start_shard("bad-owns", bad, {});
    EXPECT_NE(d->wait_for(20s), 0) << d->log();
    EXPECT_NE(d->log().find("owned workspace"), std::string::npos) << d->log();
  }
}

// The config key does what the flag does: `owns: [crossing-8]` serves only
// that workspace of the three files, and server_status says so.
TEST_F(Shards, TheOwnsKeyOfTheConfigFileNamesTheShard) {
  const fs::path config = dir_ / "mrmpd.yaml";
  {
    std::ofstream out(config);
    out << "server_id: shard-c\nowns: [crossing-8]\nworkspaces:\n";
    for (const char* f : {"demo.yaml", "crossing-8.yaml", "crossing-16.yaml"})
      out << "  - " << example(f) << "\n";
  }
  Process d({MRMPD, "--config", config.string(), "--state-dir", (dir_ / "state-c").string()},
            (dir_ / "shard-c.log").string());
  client::TeamClient team;
  auto server = team.wait_for_server("shard-c", 20s);
  ASSERT_TRUE(server) << d.log();
  EXPECT_EQ(server->owns, std::vector<std::string>{kCrossing});
  ASSERT_EQ(server->workspaces.size(), 1u);
  EXPECT_EQ(server->workspaces[0].name, kCrossing);
  EXPECT_TRUE(team.wait_for_owner(kCrossing, 10s));
  EXPECT_FALSE(team.wait_for_owner(kDemo, 1s));
}

// Two daemons that both own the demo (as with a misconfigured fleet) both
// answer each request; the team client, `mrmp plan` and a robot each use one
// daemon's answer: every plan of a request, or of a robot's goal, comes from
// the daemon whose answer arrived first.
TEST_F(Shards, TwoDaemonsAnsweringOneRequestGiveOneAnswer) {
  Spy spy;
  auto a = start_shard("twin-a", "", {"demo.yaml"});
  auto b = start_shard("twin-b", "", {"demo.yaml"});
  client::TeamClient team;
  ASSERT_EQ(wait_for_servers(team, 2).size(), 2u) << a->log() << b->log();
  ASSERT_TRUE(spy.wait_matched(2, 10s));
  const Scenario demo = io::load_scenario(example("demo.yaml"));

  const std::string id = team.submit(request_from(demo));
  auto status = team.wait(id, 90s);
  ASSERT_TRUE(status);
  ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED) << status->message;
  const std::string first = status->server_id;
  auto plans = team.plans(*status, 10s);
  ASSERT_EQ(plans.size(), demo.agents.size());
  for (const msg::RobotPlan& p : plans) EXPECT_EQ(p.server_id, first) << p.robot;
  expect_valid(demo, msg::assemble_plan(plans));
  // Both daemons did answer: the spy saw final statuses from both.
  std::set<std::string> answered;
  for (auto end = Clock::now() + 60s; answered.size() < 2 && Clock::now() < end;) {
    for (const Spy::Sample& s : spy.statuses())
      if (s.request_id == id && s.final) answered.insert(s.server_id);
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(answered, (std::set<std::string>{"twin-a", "twin-b"}));
  // The other daemon's answer, arrived since, changes nothing.
  auto again = team.wait(id, 1s);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->server_id, first);
  for (const msg::RobotPlan& p : team.plans(*again, 5s)) EXPECT_EQ(p.server_id, first);

  // A robot's goal in auto mode: both daemons plan it; the robot takes one's.
  const Agent& agent = demo.agents[0];
  client::RobotClient robot(kDemo, agent.id);
  ASSERT_TRUE(robot.wait_for_daemon(10s));
  std::mutex mutex;
  std::vector<msg::RobotPlan> taken;
  robot.on_plan([&](const msg::RobotPlan& p) {
    std::lock_guard<std::mutex> lock(mutex);
    taken.push_back(p);
  });
  robot.publish_goal(agent.model, agent.start, agent.goal);
  // The plan of its goal (the team request's plans, sent before, carry goal 0).
  std::optional<msg::RobotPlan> plan;
  for (auto end = Clock::now() + 60s; Clock::now() < end; std::this_thread::sleep_for(20ms)) {
    plan = robot.latest();
    if (plan && plan->goal_sequence != 0) break;
  }
  ASSERT_TRUE(plan && plan->goal_sequence != 0);
  std::set<std::string> planners;
  for (auto end = Clock::now() + 60s; planners.size() < 2 && Clock::now() < end;) {
    for (const Spy::Sample& p : spy.plans())
      if (p.robot == agent.id && p.goal_sequence == plan->goal_sequence)
        planners.insert(p.server_id);
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(planners.size(), 2u) << "both daemons should have planned the goal";
  std::this_thread::sleep_for(300ms);
  {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_FALSE(taken.empty());
    for (const msg::RobotPlan& p : taken) {
      if (p.goal_sequence == plan->goal_sequence) {
        EXPECT_EQ(p.server_id, plan->server_id);
      }
    }
  }
  EXPECT_EQ(robot.latest()->server_id, plan->server_id);

  // `mrmp plan` through both: one answer, and it validates.
  const std::string file = (dir_ / "demo.plan.json").string();
  std::string out;
  ASSERT_EQ(cli({"plan", example("demo.yaml"), "--out", file, "--no-progress"}, &out), 0) << out;
  ASSERT_EQ(cli({"validate", example("demo.yaml"), file}, &out), 0) << out;
}

}  // namespace
}  // namespace mrmp
