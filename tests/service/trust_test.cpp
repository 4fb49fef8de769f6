// Issue 27's service tests: hostile and oversize input from the network,
// plans across daemon restarts, and the state dir by default. Each test runs
// real mrmpd processes over loopback DDS.
#include <sys/stat.h>

#include <array>
#include <regex>

#include "mrmp/io/workspace_bundle.h"
#include "service_util.h"

namespace mrmp::test {
namespace {

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) out.insert(e.path().string());
  return out;
}

// The demo workspace as `mrmp workspace apply` sends it, renamed to `name`
// (the document's workspace.name and the sample's key), with a fresh revision.
msg::WorkspaceSpec demo_named(const std::string& name) {
  io::WorkspaceBundle b = io::read_bundle(example("demo.yaml"));
  const std::regex re("(workspace:\\s*\\n\\s*name:\\s*)[^\\n]+");
  msg::WorkspaceSpec spec;
  spec.workspace = name;
  spec.document = std::regex_replace(b.document, re, "$1\"" + name + "\"");
  EXPECT_NE(spec.document, b.document) << "the demo's workspace name was not found";
  for (const io::BundleFile& f : b.files) spec.files.push_back(msg::WorkspaceFile{f.path, f.data});
  std::vector<io::BundleFile> files = b.files;
  spec.revision = io::bundle_revision(spec.document, files);
  return spec;
}

void set_revision(msg::WorkspaceSpec* spec) {
  std::vector<io::BundleFile> files;
  for (const auto& f : spec->files) files.push_back(io::BundleFile{f.path, f.data});
  spec->revision = io::bundle_revision(spec->document, files);
}

// The status a workspace sample got, or nullopt after `timeout`.
std::optional<msg::RequestStatus> workspace_status(client::TeamClient& team,
                                                   const std::string& name,
                                                   std::chrono::milliseconds timeout) {
  return team.wait(("workspace:" + name).substr(0, 64), timeout);
}

bool serves(client::TeamClient& team, const std::string& name) {
  for (const auto& s : team.servers(2s)) {
    for (const auto& w : s.workspaces)
      if (w.name == name) return true;
  }
  return false;
}

class Trust : public Service {
 protected:
  // The daemon answers a good request with a valid plan.
  void expect_serves_demo(client::TeamClient& team) {
    const Scenario sc = io::load_scenario(example("demo.yaml"));
    auto status = team.wait(team.submit(request_from(sc)), 60s);
    ASSERT_TRUE(status);
    ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED)
        << status->error_code << ": " << status->message;
    expect_valid(sc, msg::assemble_plan(team.plans(*status, 10s)));
  }
};

TEST_F(Trust, EscapingWorkspaceNamesAreRefusedAndNothingIsWrittenOutside) {
  // The folder the names aim at: short, so that the names fit the wire's 64 characters.
  const fs::path target = fs::path("/tmp") / ("mrmp-escape-" + std::to_string(getpid()));
  fs::remove_all(target);
  fs::create_directories(target);
  struct Cleanup {
    fs::path p;
    ~Cleanup() { fs::remove_all(p); }
  } cleanup{target};
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  const fs::path state = dir_ / "state";
  // From the state dir's workspaces folder, up to / and down to the target.
  std::string up;
  for (auto p = (state / "workspaces").lexically_normal(); p.has_relative_path();
       p = p.parent_path())
    up += "../";
  const std::vector<std::string> names = {
      up.substr(3) + target.relative_path().string() + "/escape",
      (target / "escape").string(),
      "..",
      ".hidden",
      "a/b",
      "bad name"};
  const auto before = listing(target);
  const auto outside_before = listing(dir_);
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    msg::WorkspaceSpec spec = demo_named(name);
    auto error = team.apply_workspace(spec, 10s);
    ASSERT_TRUE(error);
    EXPECT_NE(error->find("invalid_identifier"), std::string::npos) << *error;
    EXPECT_FALSE(serves(team, name));
  }
  EXPECT_EQ(listing(target), before) << "the daemon wrote into the folder the names aimed at";
  // Nothing new anywhere in the test's folder but the daemon's own state and logs.
  for (const std::string& p : listing(dir_)) {
    if (outside_before.count(p)) continue;
    const bool ours = p.rfind(state.string(), 0) == 0 || p.find(".log") != std::string::npos;
    EXPECT_TRUE(ours) << "new file outside the state dir: " << p;
  }
  for (const std::string& p : listing(state)) EXPECT_EQ(p.find("escape"), std::string::npos) << p;
  const std::string log = daemon->log();
  EXPECT_NE(log.find("invalid_identifier"), std::string::npos);
  expect_serves_demo(team);
  EXPECT_TRUE(daemon->running());
}

TEST_F(Trust, DocumentsNamingFilesOutsideTheBundleAreRefused) {
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  struct Case {
    std::string name, file, expect;
  };
  const std::vector<Case> cases = {
      {"abs", "/etc/hostname", "absolute path"},
      {"climb", "../x.stl", "climbs out"},
      {"unshipped", "meshes/other.stl", "not among the files shipped"},
      {"uri", "package://robot/meshes/shelf.stl", "URI"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    msg::WorkspaceSpec spec = demo_named(c.name);
    const std::string from = "meshes/shelf.stl";
    const size_t at = spec.document.find(from);
    ASSERT_NE(at, std::string::npos);
    spec.document.replace(at, from.size(), c.file);
    set_revision(&spec);
    auto error = team.apply_workspace(spec, 10s);
    ASSERT_TRUE(error);
    EXPECT_NE(error->find("invalid_workspace"), std::string::npos) << *error;
    EXPECT_NE(error->find(c.expect), std::string::npos) << *error;
  }
  // A shipped file with an unsafe path is refused before anything is parsed.
  msg::WorkspaceSpec spec = demo_named("shipped-climb");
  spec.files.push_back(msg::WorkspaceFile{"../../x", "data"});
  set_revision(&spec);
  auto error = team.apply_workspace(spec, 10s);
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("not a relative path inside"), std::string::npos) << *error;
  expect_serves_demo(team);
}

// A workspace file of the daemon's may not name a file outside its folder:
// the daemon refuses to start, naming it, and never opens it (a FIFO there
// would block an open for reading forever).
TEST_F(Trust, WorkspaceFilesMayNotNameFilesOutsideTheirFolder) {
  const fs::path ws = dir_ / "ws";
  fs::create_directories(ws / "meshes");
  fs::copy_file(example("meshes/shelf.stl"), ws / "meshes/shelf.stl");
  const fs::path fifo = dir_ / "outside.stl";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
  std::ifstream in(example("demo.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  for (const std::string& name : {std::string("../outside.stl"), fifo.string()}) {
    SCOPED_TRACE(name);
    std::string doc = text.str();
    doc.replace(doc.find("meshes/shelf.stl"), 16, name);
    std::ofstream(ws / "demo.yaml") << doc;
    auto daemon = start_daemon({"--workspace", (ws / "demo.yaml").string()}, false);
    const int rc = daemon->wait_for(20s);
    EXPECT_EQ(rc, 2) << daemon->log();
    EXPECT_NE(daemon->log().find("outside the workspace file's folder"), std::string::npos)
        << daemon->log();
  }
  // allow_paths in the config lets the operator name more folders.
  fs::remove(fifo);
  fs::copy_file(example("meshes/shelf.stl"), fifo);
  std::ofstream(dir_ / "mrmpd.yaml") << "allow_paths: [" << dir_.string() << "]\n";
  auto daemon = start_daemon(
      {"--config", (dir_ / "mrmpd.yaml").string(), "--workspace", (ws / "demo.yaml").string()},
      false);
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s)) << daemon->log();
  EXPECT_TRUE(serves(team, io::load_scenario(example("demo.yaml")).workspace.name));
}

TEST_F(Trust, OversizeWorkspacesAndOutOfRangeOptionsGetTheirCodes) {
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  // The largest sample the wire type allows: 32 files of 16 MiB and the
  // document (about 513 MiB); the daemon's limit is 32 MiB.
  {
    msg::WorkspaceSpec spec = demo_named("huge");
    for (int i = 0; i < 31; ++i) {
      spec.files.push_back(
          msg::WorkspaceFile{"pad/" + std::to_string(i) + ".bin", std::string(16u << 20, 'x')});
    }
    set_revision(&spec);
    auto m = msg::to_msg(spec);
    spec.files.clear();
    dds::Topic<mrmp_msg_WorkspaceSpec> topic(team.participant(), dds::workspace_qos());
    // In the workspace's partition, where the daemon reads.
    dds::Publisher in_partition(team.participant(), {dds::workspace_partition("huge")});
    dds::Writer<mrmp_msg_WorkspaceSpec> writer(
        in_partition, topic,
        dds::Qos(dds::workspace_qos()).reliable(std::chrono::milliseconds(60000)));
    const auto end = Clock::now() + 10s;
    while (writer.matched() == 0 && Clock::now() < end) std::this_thread::sleep_for(10ms);
    writer.write(m.get());
    auto status = workspace_status(team, "huge", 120s);
    ASSERT_TRUE(status) << daemon->log();
    EXPECT_EQ(status->error_code, "workspace_too_large") << status->message;
  }
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  struct Case {
    const char* what;
    std::function<void(msg::TeamRequest&)> set;
    const char* code;
  };
  const std::vector<Case> cases = {
      {"conflict_tree_limit",
       [](msg::TeamRequest& r) { r.options.set("conflict_tree_limit", 2000000000); },
       "invalid_option"},
      {"improve_rounds", [](msg::TeamRequest& r) { r.options.set("focal.improve_rounds", 100000); },
       "invalid_option"},
      {"split_interval",
       [](msg::TeamRequest& r) { r.options.set("experimental.split_interval", 1 << 30); },
       "invalid_option"},
      {"time_limit", [](msg::TeamRequest& r) { r.options.set("time_limit", 1e9); },
       "time_limit_exceeded"},
      {"request_id", [](msg::TeamRequest& r) { r.request_id = "../evil"; }, "invalid_identifier"},
      {"agent id", [](msg::TeamRequest& r) { r.agents[0].id = "a/b"; }, "invalid_identifier"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    msg::TeamRequest r = request_from(sc);
    c.set(r);
    const std::string id = team.submit(r);
    auto status = team.wait(id, 30s);
    ASSERT_TRUE(status);
    EXPECT_EQ(status->state, mrmp_msg_STATE_FAILED);
    EXPECT_EQ(status->error_code, c.code) << status->message;
  }
  // A workspace whose planner defaults ask for too much: its requests get invalid_option.
  msg::WorkspaceSpec greedy = demo_named("greedy");
  const size_t planner = greedy.document.find("\nplanner:\n");
  ASSERT_NE(planner, std::string::npos);
  greedy.document.insert(planner + 10, "  roadmap: {samples: 1000000000}\n");
  set_revision(&greedy);
  ASSERT_FALSE(team.apply_workspace(greedy, 10s));
  msg::TeamRequest r = request_from(sc);
  r.workspace = "greedy";
  for (const char* key : {"seed", "roadmap.samples", "roadmap.growth_samples", "roadmap.neighbors"})
    r.options.erase(key);  // the workspace's, which are refused
  auto status = team.wait(team.submit(r), 30s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->error_code, "invalid_option") << status->message;
  EXPECT_NE(status->message.find("roadmap.samples"), std::string::npos) << status->message;
  expect_serves_demo(team);
  EXPECT_TRUE(daemon->running());
}

// A robot that stays up across a daemon's SIGKILL and restart (same state
// dir) receives the new daemon's plan for its next goal.
TEST_F(Trust, RobotClientAcrossADaemonRestartGetsItsNextPlan) {
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  const Agent& a = sc.agents.front();
  auto daemon = start_daemon();
  client::RobotClient robot(sc.workspace.name, a.id);
  ASSERT_TRUE(robot.wait_for_daemon(10s));
  robot.publish_goal(a.model, a.start, a.goal);
  auto first = robot.wait_for_plan(30s);
  ASSERT_TRUE(first) << daemon->log();
  ASSERT_EQ(first->status, mrmp_msg_STATUS_SOLVED);
  EXPECT_EQ(first->server_id, "mrmpd-test");
  EXPECT_GT(first->goal_sequence, 0u);
  daemon->signal(SIGKILL);
  daemon->wait_for(5s);
  auto second_daemon = start_daemon();
  ASSERT_TRUE(robot.wait_for_daemon(10s));
  // The next goal: back from the goal to the start.
  robot.publish_goal(a.model, a.goal, a.start);
  std::optional<msg::RobotPlan> next;
  const auto end = Clock::now() + 30s;
  while (Clock::now() < end) {
    auto p = robot.wait_for_plan(1s, first->plan_revision);
    if (p && p->goal_sequence != first->goal_sequence) {
      next = p;
      break;
    }
  }
  ASSERT_TRUE(next) << second_daemon->log();
  EXPECT_EQ(next->status, mrmp_msg_STATUS_SOLVED);
  EXPECT_EQ(next->epoch, first->epoch + 1);
  EXPECT_GT(next->plan_revision, first->plan_revision);
  ASSERT_FALSE(next->waypoints.empty());
  EXPECT_TRUE(next->waypoints.front().q.isApprox(a.goal, 1e-9));
  EXPECT_TRUE(next->waypoints.back().q.isApprox(a.start, 1e-9));
}

// Without --state-dir the daemon uses $STATE_DIRECTORY (as under systemd):
// a restart reloads the roadmaps of the last run, and a second daemon on the
// same dir refuses to start.
TEST_F(Trust, DefaultStateDirIsStableAndExclusive) {
  const fs::path sd = dir_ / "systemd-state";
  setenv("STATE_DIRECTORY", sd.c_str(), 1);
  auto start = [&](const std::string& id) {
    std::vector<std::string> argv = {MRMPD, "--server-id", id, "--workspace", example("demo.yaml")};
    return std::make_unique<Process>(argv, (dir_ / (id + ".log")).string());
  };
  auto daemon = start("first");
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  expect_serves_demo(team);
  auto rival = start("rival");
  EXPECT_EQ(rival->wait_for(20s), 3) << rival->log();
  EXPECT_NE(rival->log().find("in use by another mrmpd"), std::string::npos) << rival->log();
  // The roadmap sizes of the status published after the request.
  long vertices = 0;
  for (auto end = Clock::now() + 10s; vertices == 0 && Clock::now() < end;) {
    for (const auto& s : team.servers(2s)) {
      for (const auto& w : s.workspaces)
        for (const auto& r : w.roadmaps) vertices += r.vertices;
    }
    if (vertices == 0) std::this_thread::sleep_for(50ms);
  }
  ASSERT_GT(vertices, 0);
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait_for(20s), 0);
  auto again = start("again");
  long reloaded = -1;
  const auto end = Clock::now() + 15s;
  while (Clock::now() < end && reloaded != vertices) {
    for (const auto& s : team.servers(2s)) {
      if (s.server_id != "again") continue;
      reloaded = 0;
      for (const auto& w : s.workspaces)
        for (const auto& r : w.roadmaps) reloaded += r.vertices;
    }
  }
  unsetenv("STATE_DIRECTORY");
  EXPECT_EQ(reloaded, vertices) << again->log();
  EXPECT_TRUE(fs::exists(sd / "roadmaps"));
  EXPECT_TRUE(fs::exists(sd / "epoch"));
}

// A workspace received over DDS is saved and served again after a SIGKILL.
TEST_F(Trust, WorkspacesFromDdsSurviveARestart) {
  auto daemon = start_daemon({}, false);
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  const msg::WorkspaceSpec spec = demo_named("saved-demo");
  ASSERT_FALSE(team.apply_workspace(spec, 20s));
  daemon->signal(SIGKILL);
  daemon->wait_for(5s);
  // Until the killed daemon's liveliness lease has run out.
  for (auto end = Clock::now() + 10s; Clock::now() < end && !team.servers(100ms).empty();) {
  }
  auto again = start_daemon({}, false);
  bool found = false;
  const auto end = Clock::now() + 15s;
  while (!found && Clock::now() < end) {
    for (const auto& s : team.servers(2s)) {
      for (const auto& w : s.workspaces)
        found = found || (w.name == "saved-demo" && w.revision == spec.revision);
    }
  }
  ASSERT_TRUE(found) << again->log();
  Scenario sc = io::load_scenario(example("demo.yaml"));
  msg::TeamRequest r = request_from(sc);
  r.workspace = "saved-demo";
  auto status = team.wait(team.submit(r), 60s);
  ASSERT_TRUE(status);
  ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED) << status->message;
  sc.workspace.name = "saved-demo";
  expect_valid(sc, msg::assemble_plan(team.plans(*status, 10s)));
}

// Only the participant that sent a request may cancel it.
TEST_F(Trust, ACancelFromAnotherParticipantIsRefused) {
  auto daemon = start_daemon();
  client::TeamClient owner, other;
  ASSERT_TRUE(owner.wait_for_server(10s));
  ASSERT_TRUE(other.wait_for_server(10s));
  msg::TeamRequest r = msg::team_request_for(io::load_scenario(example("crossing-16.yaml")));
  r.options.set("algorithm", "composite-prm");
  r.options.set("time_limit", 60);
  const std::string id = owner.submit(r);
  bool planning = false;
  owner.wait(id, 5s, [&](const msg::RequestStatus& s) {
    planning = planning || s.state == mrmp_msg_STATE_PLANNING;
  });
  ASSERT_TRUE(planning);
  other.cancel(id);
  // Still planning after the foreign cancel has had time to arrive.
  std::optional<msg::RequestStatus> after;
  owner.wait(id, 2s, [&](const msg::RequestStatus& s) { after = s; });
  ASSERT_TRUE(after);
  EXPECT_EQ(after->state, mrmp_msg_STATE_PLANNING);
  EXPECT_NE(daemon->log().find("refused"), std::string::npos);
  owner.cancel(id);
  auto status = owner.wait(id, 10s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->state, mrmp_msg_STATE_CANCELLED);
}

// An ASCII STL of a box of `size` centred on the origin (12 triangles).
std::string box_stl(const Vec3& size) {
  std::ostringstream s;
  s << "solid box\n";
  const Vec3 h = size / 2;
  auto corner = [&](int i) {
    return Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  };
  // Each face as two triangles of corner indices (outward winding).
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    for (const auto& tri : {std::array<int, 3>{f[0], f[1], f[2]}, {f[0], f[2], f[3]}}) {
      const Vec3 a = corner(tri[0]), b = corner(tri[1]), c = corner(tri[2]);
      const Vec3 n = (b - a).cross(c - a).normalized();
      s << " facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n  outer loop\n";
      for (const Vec3& v : {a, b, c})
        s << "   vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
      s << "  endloop\n endfacet\n";
    }
  }
  s << "endsolid box\n";
  return s.str();
}

// A URDF whose links collide as meshes works over DDS: `mrmp plan` ships the
// meshes the URDF names with the workspace, the daemon parses them from the
// bundle (it opens no path of the client's), and the plan validates against the
// same files read locally.
TEST_F(Trust, UrdfWithMeshCollisionsIsPlannedOverDds) {
  const fs::path ws = dir_ / "ws";
  fs::create_directories(ws / "urdf");
  fs::create_directories(ws / "meshes");
  std::string urdf;
  {
    std::ifstream in(example("urdf/planar_arm.urdf"));
    std::stringstream b;
    b << in.rdbuf();
    urdf = b.str();
  }
  // Both arm links collide as meshes, named relative to the URDF's folder.
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"<box size=\"1.0 0.15 0.15\"/>", "<mesh filename=\"../meshes/upper_arm.stl\"/>"},
           {"<box size=\"0.8 0.12 0.12\"/>", "<mesh filename=\"../meshes/forearm.stl\"/>"}}) {
    const size_t at = urdf.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    urdf.replace(at, from.size(), to);
  }
  std::ofstream(ws / "urdf" / "mesh_arm.urdf") << urdf;
  std::ofstream(ws / "meshes" / "upper_arm.stl") << box_stl(Vec3(1.0, 0.15, 0.15));
  std::ofstream(ws / "meshes" / "forearm.stl") << box_stl(Vec3(0.8, 0.12, 0.12));
  std::string doc;
  {
    std::ifstream in(example("two-arms.yaml"));
    std::stringstream b;
    b << in.rdbuf();
    doc = b.str();
  }
  doc.replace(doc.find("urdf/planar_arm.urdf"), 20, "urdf/mesh_arm.urdf");
  doc.replace(doc.find("two-arms-cell"), 13, "mesh-arms");
  doc.replace(doc.find("time_limit: 60"), 14, "time_limit: 30");
  const fs::path scenario = ws / "mesh-arms.yaml";
  std::ofstream(scenario) << doc;
  // The scenario really collides through the meshes.
  const Scenario sc = io::load_scenario(scenario.string());
  ASSERT_EQ(sc.robot_models.count("arm"), 1u);

  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  const fs::path out = dir_ / "mesh-arms.plan.json";
  std::string log;
  ASSERT_EQ(cli({"plan", scenario.string(), "-o", out.string(), "--no-progress"}, &log), 0) << log;
  expect_valid(sc, io::load_plan(out.string()));
  // The daemon kept the bundle, meshes included, in its own state dir.
  const fs::path saved = dir_ / "state" / "workspaces" / "mesh-arms" / "files";
  EXPECT_TRUE(fs::is_regular_file(saved / "meshes" / "forearm.stl")) << daemon->log();
  EXPECT_TRUE(fs::is_regular_file(saved / "meshes" / "upper_arm.stl"));
  EXPECT_TRUE(fs::is_regular_file(saved / "urdf" / "mesh_arm.urdf"));
  EXPECT_TRUE(daemon->running());
}

}  // namespace
}  // namespace mrmp::test
