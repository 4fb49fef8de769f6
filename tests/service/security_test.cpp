// DDS Security over loopback: a real mrmpd and real clients, each with its
// own identity from deploy/security/make-identities.sh, under the loopback
// profile merged with deploy/cyclonedds-secure.xml (authentication, access
// control, encryption). This process is the operator (TeamClient); robots,
// the daemon and intruders are separate processes: `mrmp robot`, `mrmp watch`,
// `mrmp plan`, and this executable run as `--probe` (which topics, writers and
// readers an identity may create) or `--intruder` (publishes workspaces, a
// cancel and a forged plan with the raw wrappers). Every plan is validated.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "mrmp/io/workspace_bundle.h"
#include "service_util.h"

namespace mrmp {
namespace {

using namespace mrmp::test;
using namespace std::chrono_literals;

const std::string kSourceDir = MRMP_SOURCE_DIR;
const std::string kLoopback = "file://" + kSourceDir + "/deploy/cyclonedds-loopback.xml";
const std::string kSecure = kLoopback + ",file://" + kSourceDir + "/deploy/cyclonedds-secure.xml";
const std::string kScript = kSourceDir + "/deploy/security/make-identities.sh";
const std::string kRooms = kSourceDir + "/tests/data/walled-room.yaml";  // workspace 'rooms'

// ---------------------------------------------------------------------------
// Helper modes of this executable (see main below).

const char* outcome(dds_return_t rc) {
  if (rc >= 0) return "ok";
  return rc == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY ? "denied" : dds_strretcode(rc);
}

// "<topic> topic=<ok|denied> writer=<ok|denied|-> reader=<ok|denied|->"
template <class T>
void probe(const dds::Participant& p, const dds::Qos& qos) {
  std::string topic = "ok", writer = "-", reader = "-";
  try {
    dds::Topic<T> t(p, qos);
    try {
      dds::Writer<T> w(p, t, qos);
      writer = "ok";
    } catch (const dds::DdsError& e) {
      writer = outcome(e.code());
    }
    try {
      dds::Reader<T> r(p, t, qos);
      reader = "ok";
    } catch (const dds::DdsError& e) {
      reader = outcome(e.code());
    }
  } catch (const dds::DdsError& e) {
    topic = outcome(e.code());
  }
  std::printf("%s topic=%s writer=%s reader=%s\n", dds::TopicTraits<T>::name(), topic.c_str(),
              writer.c_str(), reader.c_str());
}

int probe_main() {
  try {
    dds::Participant p;
    probe<mrmp_msg_WorkspaceSpec>(p, dds::workspace_qos());
    probe<mrmp_msg_RobotGoal>(p, dds::robot_goal_qos());
    probe<mrmp_msg_TeamRequest>(p, dds::team_request_qos());
    probe<mrmp_msg_RobotPlan>(p, dds::plan_qos());
    probe<mrmp_msg_RequestStatus>(p, dds::request_status_qos());
    probe<mrmp_msg_CancelRequest>(p, dds::cancel_qos());
    probe<mrmp_msg_ServerStatus>(p, dds::server_status_qos(2000ms));
    probe<mrmp_msg_Ping>(p, dds::ping_qos());
    probe<dds::PongTag>(p, dds::ping_qos());
  } catch (const dds::DdsError& e) {
    std::printf("participant: %s\n", outcome(e.code()));
    return 3;
  }
  return 0;
}

// One writer of the intruder: created if allowed, its samples written once it
// matched a reader (or the match wait ran out), its largest match count kept.
template <class T>
struct Attempt {
  std::unique_ptr<dds::Topic<T>> topic;
  std::unique_ptr<dds::Writer<T>> writer;
  uint32_t matched = 0;
  // `parent`: the participant (the default partition) or a publisher.
  Attempt(const dds::Participant& p, const dds::Entity& parent, const dds::Qos& qos) {
    const char* name = dds::TopicTraits<T>::name();
    try {
      topic = std::make_unique<dds::Topic<T>>(p, qos);
      writer = std::make_unique<dds::Writer<T>>(parent, *topic, qos);
      std::printf("writer %s: ok\n", name);
    } catch (const dds::DdsError& e) {
      std::printf("writer %s: %s (%s)\n", name, outcome(e.code()), topic ? "writer" : "topic");
    }
  }
  void track() {
    if (writer) matched = std::max(matched, writer->matched());
  }
  void write(const T& sample, const std::string& what) {
    if (writer) std::printf("write %s: %d\n", what.c_str(), writer->try_write(sample));
  }
  void report() const {
    if (writer) std::printf("matched %s: %u\n", dds::TopicTraits<T>::name(), matched);
  }
};

// --intruder [--workspace FILE]... [--tamper FILE] [--cancel ID] [--plan WS/ROBOT]
//            [--match-wait S] [--hold S]
// --tamper publishes FILE's workspace with its document changed (a new revision).
int intruder_main(int argc, char** argv) {
  std::vector<std::string> workspaces;
  std::string tamper, cancel, plan;
  double match_wait = 3, hold = 1;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--workspace") workspaces.push_back(v);
    if (k == "--tamper") tamper = v;
    if (k == "--cancel") cancel = v;
    if (k == "--plan") plan = v;
    if (k == "--match-wait") match_wait = std::atof(v.c_str());
    if (k == "--hold") hold = std::atof(v.c_str());
  }
  try {
    dds::Participant p;
    std::printf("participant: ok\n");
    std::fflush(stdout);
    // Workspaces and plans in the partitions of the workspaces they name,
    // where daemons and robots read; the cancel in the default partition.
    std::vector<std::string> partitions;
    for (const std::string& file : workspaces)
      partitions.push_back(dds::workspace_partition(io::read_bundle(file).name));
    if (!tamper.empty())
      partitions.push_back(dds::workspace_partition(io::read_bundle(tamper).name));
    if (!plan.empty())
      partitions.push_back(dds::workspace_partition(plan.substr(0, plan.find('/'))));
    dds::Publisher in_workspaces(p, partitions);
    Attempt<mrmp_msg_WorkspaceSpec> ws(p, in_workspaces, dds::workspace_qos());
    Attempt<mrmp_msg_CancelRequest> cn(p, p, dds::cancel_qos());
    Attempt<mrmp_msg_RobotPlan> pl(p, in_workspaces, dds::plan_qos());
    auto track = [&] {
      ws.track();
      cn.track();
      pl.track();
    };
    // Volatile samples (the cancel) written before a match would be lost
    // with or without security: wait for readers first, up to match_wait.
    auto all_matched = [&] {
      return (!ws.writer || ws.matched) && (!cn.writer || cn.matched) && (!pl.writer || pl.matched);
    };
    const auto matched_by = Clock::now() + std::chrono::duration<double>(match_wait);
    while (Clock::now() < matched_by && !all_matched()) {
      track();
      std::this_thread::sleep_for(20ms);
    }
    auto spec_of = [](const io::WorkspaceBundle& b) {
      msg::WorkspaceSpec s;
      s.workspace = b.name;
      s.revision = b.revision;
      s.document = b.document;
      for (const io::BundleFile& f : b.files) s.files.push_back({f.path, f.data});
      return s;
    };
    for (const std::string& file : workspaces) {
      const msg::WorkspaceSpec s = spec_of(io::read_bundle(file));
      ws.write(msg::to_msg(s).get(), s.workspace);
    }
    if (!tamper.empty()) {
      io::WorkspaceBundle b = io::read_bundle(tamper);
      b.document += "\n# tampered with by an intruder\n";
      b.revision = io::bundle_revision(b.document, b.files);
      ws.write(msg::to_msg(spec_of(b)).get(), "tampered " + b.name);
    }
    if (!cancel.empty()) {
      mrmp_msg_CancelRequest m{};
      msg::set(m.request_id, cancel, "request_id");
      msg::set(m.client_id, "intruder", "client_id");
      cn.write(m, "cancel");
    }
    if (!plan.empty()) {
      msg::RobotPlan f;
      f.workspace = plan.substr(0, plan.find('/'));
      f.robot = plan.substr(plan.find('/') + 1);
      f.request_id = "forged-by-intruder";
      f.server_id = "intruder";
      f.plan_revision = uint64_t{1} << 62;
      f.status = mrmp_msg_STATUS_SOLVED;
      f.algorithm = "cbs-mp";
      f.objective = "sum_of_costs";
      f.waypoints = {Waypoint{0.0, Eigen::Vector2d(1, 1)}, Waypoint{0.1, Eigen::Vector2d(1, 1)}};
      f.team = {f.robot};
      pl.write(msg::to_msg(f).get(), "plan");
    }
    std::fflush(stdout);
    const auto held_until = Clock::now() + std::chrono::duration<double>(hold);
    while (Clock::now() < held_until) {
      track();
      std::this_thread::sleep_for(20ms);
    }
    ws.report();
    cn.report();
    pl.report();
  } catch (const std::exception& e) {
    std::printf("participant: %s\n", e.what());
    return 3;
  }
  return 0;
}

// ---------------------------------------------------------------------------
// The tests.

// "key: value" lines of a helper's output (the first value per key).
std::map<std::string, std::string> fields(const std::string& out) {
  std::map<std::string, std::string> f;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    const size_t colon = line.find(": ");
    if (colon != std::string::npos) f.emplace(line.substr(0, colon), line.substr(colon + 2));
  }
  return f;
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class SecureService : public Service {
 protected:
  void SetUp() override {
    Service::SetUp();
    self_ = fs::read_symlink("/proc/self/exe").string();
    security_ = dir_ / "security";
    std::string out;
    ASSERT_EQ(make_identities(security_, {}, &out), 0) << out;  // mrmpd, operator, robot
    // This process is the operator.
    setenv("CYCLONEDDS_URI", kSecure.c_str(), 1);
    setenv("MRMP_SECURITY_DIR", security_.c_str(), 1);
    setenv("MRMP_SECURITY_IDENTITY", "operator", 1);
  }

  int make_identities(const fs::path& out_dir, std::vector<std::string> args, std::string* out) {
    args.insert(args.begin(), {"/bin/bash", kScript, out_dir.string()});
    return run({}, args, out, 60s);
  }

  // Environment changes for a child process (through /usr/bin/env): one of
  // this fleet's identities...
  static std::vector<std::string> as(const std::string& identity) {
    return {"MRMP_SECURITY_IDENTITY=" + identity};
  }
  // ...or no security at all: the plain loopback profile, on the same domain
  // and tag, or with a suffix to the tag, apart from this test's fleet.
  std::vector<std::string> plain(const std::string& tag_suffix = "") const {
    std::vector<std::string> env = {"-u", "MRMP_SECURITY_DIR", "-u", "MRMP_SECURITY_IDENTITY",
                                    "CYCLONEDDS_URI=" + kLoopback};
    if (!tag_suffix.empty())
      env.push_back(std::string("MRMP_DDS_TAG=") + std::getenv("MRMP_DDS_TAG") + tag_suffix);
    return env;
  }

  std::unique_ptr<Process> spawn(const std::vector<std::string>& env,
                                 const std::vector<std::string>& argv, const std::string& log) {
    std::vector<std::string> all = {"/usr/bin/env"};
    all.insert(all.end(), env.begin(), env.end());
    all.insert(all.end(), argv.begin(), argv.end());
    return std::make_unique<Process>(all, (dir_ / log).string());
  }
  int run(const std::vector<std::string>& env, const std::vector<std::string>& argv,
          std::string* out, std::chrono::milliseconds timeout = 60s) {
    auto p = spawn(env, argv, "run-" + std::to_string(++runs_) + ".log");
    const int rc = p->wait_for(timeout);
    if (out) *out = p->log();
    return rc;
  }

  // mrmpd as the `mrmpd` identity (or without security: plain(...) as env).
  std::unique_ptr<Process> start_mrmpd(const std::vector<std::string>& workspaces,
                                       std::vector<std::string> env = as("mrmpd"),
                                       const std::string& name = "secure") {
    std::vector<std::string> argv = {
        MRMPD,         "--state-dir",   (dir_ / ("state-" + name)).string(),
        "--server-id", "mrmpd-" + name, "--log-level",
        "debug"};
    for (const std::string& w : workspaces) {
      argv.push_back("--workspace");
      argv.push_back(example(w));
    }
    return spawn(env, argv, "mrmpd-" + name + ".log");
  }

  // The intruder, as a child process with `env`.
  int intrude(const std::vector<std::string>& env, const std::vector<std::string>& args,
              std::string* out) {
    std::vector<std::string> argv = {self_, "--intruder"};
    argv.insert(argv.end(), args.begin(), args.end());
    return run(env, argv, out);
  }

  // The revision of `workspace` that the live daemon serves (0: none).
  static uint64_t served_revision(client::TeamClient& team, const std::string& workspace) {
    for (const msg::ServerStatus& s : team.servers(3s)) {
      for (const msg::WorkspaceInfo& w : s.workspaces) {
        if (w.name == workspace) return w.revision;
      }
    }
    return 0;
  }

  static msg::WorkspaceSpec spec_of(const io::WorkspaceBundle& b) {
    msg::WorkspaceSpec s;
    s.workspace = b.name;
    s.revision = b.revision;
    s.document = b.document;
    for (const io::BundleFile& f : b.files) s.files.push_back({f.path, f.data});
    return s;
  }

  // A request the daemon works on for long: CompositePRM on the 16-robot crossing.
  static msg::TeamRequest long_request(double time_limit) {
    msg::TeamRequest r = msg::team_request_for(io::load_scenario(example("crossing-16.yaml")));
    r.options.set("algorithm", "composite-prm");
    r.options.set("time_limit", time_limit);
    return r;
  }

  fs::path security_;
  std::string self_;
  int runs_ = 0;
};

// Each identity may create exactly the topics, writers and readers of its
// role (checked locally by the access-control plugin against its signed
// permissions); a process without an identity, or with a permissions
// document edited after signing, gets no participant at all.
TEST_F(SecureService, EachIdentityCreatesOnlyTheWritersAndReadersOfItsRole) {
  std::string out;
  ASSERT_EQ(make_identities(security_, {"--robot", "agv-1"}, &out), 0) << out;
  EXPECT_NE(out.find("(1 new)"), std::string::npos) << out;  // the CAs and the others are kept
  const std::set<std::string> all = {"workspace",     "robot_goal",     "team_request",
                                     "plan",          "request_status", "cancel",
                                     "server_status", "ping",           "pong"};
  struct Role {
    std::string identity;
    std::set<std::string> writes, reads;
  };
  const std::vector<Role> roles = {
      {"mrmpd",
       {"plan", "request_status", "server_status", "pong"},
       {"workspace", "robot_goal", "team_request", "cancel", "ping"}},
      {"operator",
       {"workspace", "team_request", "cancel", "ping"},
       {"plan", "request_status", "server_status", "pong"}},
      {"robot", {"robot_goal"}, {"plan", "request_status", "server_status"}},
      {"agv-1", {"robot_goal"}, {"plan", "request_status", "server_status"}},
  };
  for (const Role& role : roles) {
    SCOPED_TRACE(role.identity);
    ASSERT_EQ(run(as(role.identity), {self_, "--probe"}, &out), 0) << out;
    for (const std::string& t : all) {
      const bool w = role.writes.count(t) > 0, r = role.reads.count(t) > 0;
      const std::string expected = "mrmp/" + t + " topic=" + (w || r ? "ok" : "denied") +
                                   " writer=" + (w ? "ok" : (r ? "denied" : "-")) +
                                   " reader=" + (r ? "ok" : (w ? "denied" : "-"));
      EXPECT_NE(out.find(expected + "\n"), std::string::npos) << expected << "\n" << out;
    }
  }
  EXPECT_EQ(run({"-u", "MRMP_SECURITY_IDENTITY"}, {self_, "--probe"}, &out), 3) << out;
  EXPECT_NE(out.find("MRMP_SECURITY_IDENTITY"), std::string::npos) << out;
  // The robot's signed permissions, edited to let it write workspaces.
  const fs::path edited = dir_ / "edited";
  fs::copy(security_, edited, fs::copy_options::recursive);
  const fs::path p7s = edited / "identities" / "robot" / "permissions.p7s";
  std::ifstream in(p7s);
  std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string goal = "<topic>mrmp/robot_goal</topic>";
  const size_t at = doc.find(goal);
  ASSERT_NE(at, std::string::npos);
  doc.replace(at, goal.size(), "<topic>mrmp/workspace</topic>");
  std::ofstream(p7s, std::ios::trunc) << doc;
  EXPECT_EQ(run({"MRMP_SECURITY_DIR=" + edited.string(), "MRMP_SECURITY_IDENTITY=robot"},
                {self_, "--probe"}, &out),
            3)
      << out;
  EXPECT_NE(out.find("local permissions"), std::string::npos) << out;
}

// (a) The operator applies a workspace to a daemon that started with none;
// four robots, each with an identity of its own made while the daemon runs
// (one more make-identities.sh call, nothing restarted), publish goals for
// one team, the operator names the team, and every robot receives its own
// plan; together the plans validate, and they are what the operator sees.
TEST_F(SecureService, OperatorAppliesAWorkspaceAndRobotsReceiveValidPlans) {
  auto daemon = start_mrmpd({});
  client::TeamClient team;  // operator
  ASSERT_TRUE(team.wait_for_server(15s)) << daemon->log();
  const io::WorkspaceBundle bundle = io::read_bundle(example("demo.yaml"));
  auto error = team.apply_workspace(spec_of(bundle), 20s);
  ASSERT_FALSE(error) << *error << daemon->log();
  EXPECT_EQ(served_revision(team, "demo-warehouse"), bundle.revision);

  const Scenario sc = io::load_scenario(example("demo.yaml"));
  std::vector<std::string> add;
  for (const Agent& a : sc.agents) add.insert(add.end(), {"--robot", a.id});
  std::string out;
  ASSERT_EQ(make_identities(security_, add, &out), 0) << out;
  EXPECT_NE(out.find("(4 new)"), std::string::npos) << out;
  std::vector<std::unique_ptr<Process>> robots;
  for (const Agent& a : sc.agents) {
    std::vector<std::string> args = {MRMP,          "--log-level",
                                     "info",        "robot",
                                     "--workspace", sc.workspace.name,
                                     "--id",        a.id,
                                     "--model",     a.model,
                                     "--team",      "t-sec",
                                     "--timeout",   "60",
                                     "--out",       (dir_ / (a.id + ".json")).string(),
                                     "--start"};
    for (Eigen::Index i = 0; i < a.start.size(); ++i) args.push_back(std::to_string(a.start[i]));
    args.push_back("--goal");
    for (Eigen::Index i = 0; i < a.goal.size(); ++i) args.push_back(std::to_string(a.goal[i]));
    robots.push_back(spawn(as(a.id), args, "robot-" + a.id + ".log"));
  }
  // Name the team once every robot published its goal (as the service test does).
  const auto published_by = Clock::now() + 20s;
  auto all_published = [&] {
    return std::all_of(robots.begin(), robots.end(), [](const auto& r) {
      return r->log().find("goal published") != std::string::npos;
    });
  };
  while (!all_published() && Clock::now() < published_by) std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(all_published()) << robots[0]->log();
  std::this_thread::sleep_for(500ms);
  std::optional<msg::RequestStatus> status;
  for (int attempt = 0; attempt < 10; ++attempt) {
    msg::TeamRequest r;
    r.workspace = sc.workspace.name;
    r.team_id = "t-sec";
    r.options.set("time_limit", 60);
    r.options.set("seed", 1);
    status = team.wait(team.submit(r), 60s);
    ASSERT_TRUE(status) << daemon->log();
    if (status->state == mrmp_msg_STATE_SOLVED && status->robots.size() == sc.agents.size()) break;
    std::this_thread::sleep_for(500ms);
  }
  ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED) << status->error_code << ": " << status->message;
  ASSERT_EQ(status->robots.size(), sc.agents.size());
  Plan plan;
  for (size_t i = 0; i < robots.size(); ++i) {
    ASSERT_EQ(robots[i]->wait_for(30s), 0) << robots[i]->log();
    EXPECT_NE(robots[i]->log().find(status->request_id), std::string::npos) << robots[i]->log();
    Plan one = io::load_plan((dir_ / (sc.agents[i].id + ".json")).string());
    ASSERT_EQ(one.agents.size(), 1u);
    EXPECT_EQ(one.agents[0].id, sc.agents[i].id);
    if (i == 0) {
      plan = one;
    } else {
      plan.agents.push_back(one.agents[0]);
    }
  }
  expect_valid(sc, plan);
  const Plan seen = msg::assemble_plan(team.plans(*status, 10s));
  expect_same_plan(seen, plan);
}

// (b) A participant without an identity, on the same domain and tag, reads
// no plan while a robot's late-joining reader gets all four; what it
// publishes (a new workspace, the demo's workspace changed, a forged plan)
// is written but matches no reader, and reaches neither the daemon nor the
// robots.
TEST_F(SecureService, ParticipantWithoutIdentityCanNeitherReadNorPublish) {
  auto daemon = start_mrmpd({"demo.yaml"});
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(15s)) << daemon->log();
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  auto status = team.wait(team.submit(request_from(sc)), 60s);
  ASSERT_TRUE(status) << daemon->log();
  ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED) << status->error_code << ": " << status->message;
  expect_valid(sc, msg::assemble_plan(team.plans(*status, 10s)));
  const std::string request = status->request_id;
  const uint64_t revision = served_revision(team, "demo-warehouse");
  ASSERT_NE(revision, 0u);

  // Reading: both join late, side by side, for 3 s.
  auto robot_watch = spawn(as("robot"), {MRMP, "watch", "--duration", "3"}, "watch-robot.log");
  auto plain_watch = spawn(plain(), {MRMP, "watch", "--duration", "3"}, "watch-plain.log");
  ASSERT_EQ(robot_watch->wait_for(30s), 0) << robot_watch->log();
  ASSERT_EQ(plain_watch->wait_for(30s), 0) << plain_watch->log();
  for (const Agent& a : sc.agents) {
    EXPECT_NE(robot_watch->log().find("demo-warehouse/" + a.id + "  request " + request),
              std::string::npos)
        << robot_watch->log();
  }
  EXPECT_EQ(plain_watch->log().find("request "), std::string::npos) << plain_watch->log();

  // Publishing, while a robot watches shuttle-1's plan.
  auto watch = spawn(as("robot"), {MRMP, "watch", "--robot", "shuttle-1", "--duration", "4"},
                     "watch-shuttle.log");
  std::string out;
  ASSERT_EQ(intrude(plain(),
                    {"--workspace", kRooms, "--tamper", example("demo.yaml"), "--plan",
                     "demo-warehouse/shuttle-1", "--match-wait", "2", "--hold", "0.5"},
                    &out),
            0)
      << out;
  auto f = fields(out);
  for (const char* w : {"writer mrmp/workspace", "writer mrmp/plan"})
    EXPECT_EQ(f[w], "ok") << w << "\n" << out;
  for (const char* w : {"write rooms", "write tampered demo-warehouse", "write plan"})
    EXPECT_EQ(f[w], "0") << w << "\n" << out;  // written, locally...
  for (const char* m : {"matched mrmp/workspace", "matched mrmp/plan"})
    EXPECT_EQ(f[m], "0") << m << "\n" << out;  // ...for no reader
  ASSERT_EQ(watch->wait_for(30s), 0) << watch->log();
  EXPECT_NE(watch->log().find("request " + request), std::string::npos) << watch->log();
  EXPECT_EQ(watch->log().find("forged"), std::string::npos) << watch->log();
  // Neither workspace reached the daemon, which serves the demo's revision still.
  EXPECT_EQ(served_revision(team, "rooms"), 0u);
  EXPECT_EQ(served_revision(team, "demo-warehouse"), revision);
  EXPECT_EQ(daemon->log().find("'rooms'"), std::string::npos) << daemon->log();
  EXPECT_EQ(daemon->log().find("replaces"), std::string::npos) << daemon->log();
  // A robot joining now receives the daemon's plan.
  ASSERT_EQ(run(as("robot"),
                {MRMP, "robot", "--workspace", "demo-warehouse", "--id", "shuttle-1", "--no-goal",
                 "--timeout", "10"},
                &out),
            0)
      << out;
  EXPECT_NE(out.find("request " + request), std::string::npos) << out;
  EXPECT_TRUE(daemon->running()) << daemon->log();
}

// (c) A robot may not publish a workspace or a cancel: its permissions deny
// the topics (and a plan writer), so nothing is created. A robot that signs
// itself wider permissions with a CA of its own creates its writers, but the
// daemon checks remote permissions against the fleet's permissions CA and
// accepts none of it: a running request is not cancelled, no workspace is
// added or changed, and the daemon keeps serving the operator.
TEST_F(SecureService, RobotCannotPublishAWorkspaceOrACancel) {
  // The forged fleet directory: the real identity CA and the robot's real
  // certificate and key, with an attacker's permissions CA, governance and
  // allow-everything permissions for the robot's subject.
  const fs::path attacker = dir_ / "attacker", forged = dir_ / "forged";
  const fs::path robot = forged / "identities" / "robot";
  std::string out;
  ASSERT_EQ(make_identities(attacker, {}, &out), 0) << out;
  fs::create_directories(robot);
  fs::copy_file(security_ / "identity_ca.pem", forged / "identity_ca.pem");
  fs::copy_file(attacker / "permissions_ca.pem", forged / "permissions_ca.pem");
  fs::copy_file(attacker / "governance.p7s", forged / "governance.p7s");
  for (const char* file : {"cert.pem", "key.pem"})
    fs::copy_file(security_ / "identities" / "robot" / file, robot / file);
  const std::string any =
      "<topics><topic>*</topic></topics><partitions><partition>*</partition></partitions>";
  std::ofstream(robot / "permissions.xml")
      << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds><permissions><grant name=\"all\">"
      << "<subject_name>CN=robot,OU=robot,O=mrmp</subject_name><validity>"
      << "<not_before>2000-01-01T00:00:00</not_before><not_after>2100-01-01T00:00:00</not_after>"
      << "</validity><allow_rule><domains><id_range><min>0</min><max>230</max></id_range>"
      << "</domains><publish>" << any << "</publish><subscribe>" << any
      << "</subscribe></allow_rule><default>ALLOW</default></grant></permissions></dds>\n";
  ASSERT_EQ(run({},
                {"/usr/bin/openssl", "smime", "-sign", "-text", "-in",
                 (robot / "permissions.xml").string(), "-out", (robot / "permissions.p7s").string(),
                 "-signer", (attacker / "permissions_ca.pem").string(), "-inkey",
                 (attacker / "ca" / "permissions_ca.key").string()},
                &out),
            0)
      << out;

  auto daemon = start_mrmpd({"demo.yaml", "crossing-16.yaml"});
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(15s)) << daemon->log();
  const uint64_t revision = served_revision(team, "demo-warehouse");
  ASSERT_NE(revision, 0u);
  // Runs until cancelled (a limit far beyond this test), so that "still runs"
  // below does not depend on how long the intruder takes.
  const std::string id = team.submit(long_request(3000));
  ASSERT_TRUE(wait_for_state(team, id, mrmp_msg_STATE_PLANNING, 60s)) << daemon->log();

  const std::vector<std::string> args = {
      "--workspace",  kRooms, "--tamper", example("demo.yaml"),
      "--cancel",     id,     "--plan",   "demo-warehouse/shuttle-1",
      "--match-wait", "2",    "--hold",   "0.5"};
  ASSERT_EQ(intrude(as("robot"), args, &out), 0) << out;
  auto f = fields(out);
  EXPECT_EQ(f["writer mrmp/workspace"], "denied (topic)") << out;
  EXPECT_EQ(f["writer mrmp/cancel"], "denied (topic)") << out;
  EXPECT_EQ(f["writer mrmp/plan"], "denied (writer)") << out;
  EXPECT_EQ(out.find("write "), std::string::npos) << out;

  ASSERT_EQ(
      intrude({"MRMP_SECURITY_DIR=" + forged.string(), "MRMP_SECURITY_IDENTITY=robot"}, args, &out),
      0)
      << out;
  f = fields(out);
  for (const char* w : {"writer mrmp/workspace", "writer mrmp/cancel", "writer mrmp/plan"})
    EXPECT_EQ(f[w], "ok") << w << "\n" << out;
  for (const char* w :
       {"write rooms", "write tampered demo-warehouse", "write cancel", "write plan"})
    EXPECT_EQ(f[w], "0") << w << "\n" << out;
  for (const char* m : {"matched mrmp/workspace", "matched mrmp/cancel", "matched mrmp/plan"})
    EXPECT_EQ(f[m], "0") << m << "\n" << out;
  EXPECT_NE(daemon->log().find("permissions"), std::string::npos) << daemon->log();

  // Nothing reached the daemon: the request still runs, no cancel of it was
  // logged, no workspace was added or replaced.
  EXPECT_FALSE(team.wait(id, 300ms)) << "the request ended";
  EXPECT_EQ(daemon->log().find("cancel of " + id), std::string::npos) << daemon->log();
  EXPECT_EQ(daemon->log().find("'rooms'"), std::string::npos) << daemon->log();
  EXPECT_EQ(served_revision(team, "rooms"), 0u);
  EXPECT_EQ(served_revision(team, "demo-warehouse"), revision);
  // The daemon still serves: the operator's cancel stops the request...
  team.cancel(id);
  auto status = team.wait(id, 60s);  // a bound against hanging, not a measurement
  ASSERT_TRUE(status) << daemon->log();
  EXPECT_EQ(status->state, mrmp_msg_STATE_CANCELLED);
  EXPECT_EQ(count(daemon->log(), "cancel of " + id), 1u) << daemon->log();
  // ...and a new request is answered with a valid plan.
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  status = team.wait(team.submit(request_from(sc)), 60s);
  ASSERT_TRUE(status) << daemon->log();
  ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED) << status->error_code << ": " << status->message;
  expect_valid(sc, msg::assemble_plan(team.plans(*status, 10s)));
}

// (d) The same request through a secured daemon and through a daemon without
// security (on another discovery tag) gives the same plan: the same cost and
// waypoints. Without security the intruder of (b) and (c) gets through, as
// those tests rule out: its workspace is added, its forged plan reaches a
// robot's reader, its cancel reaches the daemon.
TEST_F(SecureService, SamePlanWithAndWithoutSecurity) {
  auto secure = start_mrmpd({"demo.yaml"});
  auto open = start_mrmpd({"demo.yaml"}, plain("_plain"), "plain");
  const std::string secure_plan = (dir_ / "secure.json").string();
  const std::string plain_plan = (dir_ / "plain.json").string();
  std::string out;
  ASSERT_EQ(
      run({},  // the operator
          {MRMP, "plan", example("demo.yaml"), "--out", secure_plan, "--server-timeout", "15"},
          &out),
      0)
      << out << secure->log();
  ASSERT_EQ(run(plain("_plain"),
                {MRMP, "plan", example("demo.yaml"), "--out", plain_plan, "--server-timeout", "15"},
                &out),
            0)
      << out << open->log();
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  const Plan a = io::load_plan(secure_plan), b = io::load_plan(plain_plan);
  expect_valid(sc, a);
  expect_valid(sc, b);
  expect_same_plan(a, b);
  EXPECT_NE(secure->log().find("solved"), std::string::npos) << secure->log();
  EXPECT_NE(open->log().find("solved"), std::string::npos) << open->log();

  auto watch = spawn(plain("_plain"), {MRMP, "watch", "--robot", "shuttle-1", "--duration", "4"},
                     "watch-plain.log");
  ASSERT_EQ(intrude(plain("_plain"),
                    {"--workspace", kRooms, "--cancel", "req-of-intruder", "--plan",
                     "demo-warehouse/shuttle-1", "--match-wait", "5", "--hold", "0.5"},
                    &out),
            0)
      << out;
  auto f = fields(out);
  for (const char* m : {"matched mrmp/workspace", "matched mrmp/cancel", "matched mrmp/plan"})
    EXPECT_NE(f[m], "0") << m << "\n" << out;
  std::string status;
  for (int i = 0; i < 50 && status.find("workspace rooms") == std::string::npos; ++i) {
    run(plain("_plain"), {MRMP, "status", "--timeout", "3"}, &status);
    if (status.find("workspace rooms") == std::string::npos) std::this_thread::sleep_for(100ms);
  }
  EXPECT_NE(status.find("workspace rooms"), std::string::npos) << status << open->log();
  EXPECT_NE(open->log().find("cancel of req-of-intruder"), std::string::npos) << open->log();
  ASSERT_EQ(watch->wait_for(30s), 0) << watch->log();
  EXPECT_NE(watch->log().find("request forged-by-intruder"), std::string::npos) << watch->log();
}

}  // namespace
}  // namespace mrmp

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "--probe") == 0) return mrmp::probe_main();
  if (argc >= 2 && std::strcmp(argv[1], "--intruder") == 0) return mrmp::intruder_main(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
