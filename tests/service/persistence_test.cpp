// The daemon's persistent roadmaps, end to end: real mrmpd processes with a
// state directory, restarted, killed, fed damaged files and a full disk.
#include <algorithm>
#include <random>
#include <regex>

#include "mrmp/core/team.h"
#include "mrmp/io/scenario_writer.h"
#include "service_util.h"

namespace mrmp {
namespace {

using namespace mrmp::test;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

class Persistence : public Service {
 protected:
  // The demo planned through the daemon; returns the final status.
  // The request repeats sc's roadmap settings, which must be the workspace's.
  std::optional<msg::RequestStatus> plan_demo(client::TeamClient& team, const Scenario& sc) {
    return team.wait(team.submit(request_from(sc, 60)), 90s);
  }
  // A daemon whose one workspace is `sc` (its roadmap settings included).
  std::unique_ptr<Process> start_daemon_for(const Scenario& sc,
                                            std::vector<std::string> extra = {}) {
    const std::string file = (dir_ / (sc.workspace.name + "-workspace.yaml")).string();
    io::save_scenario(sc, file);
    extra.insert(extra.begin(), {"--workspace", file});
    return start_daemon(extra, false);
  }
  // Roadmap sizes the live daemon reports for `workspace`, by key.
  std::map<std::string, std::pair<long, long>> sizes(client::TeamClient& team,
                                                     const std::string& workspace) {
    std::map<std::string, std::pair<long, long>> out;
    for (const auto& s : team.servers(5s)) {
      for (const auto& w : s.workspaces) {
        if (w.name != workspace) continue;
        for (const auto& r : w.roadmaps) out[r.key] = {r.vertices, r.edges};
      }
    }
    return out;
  }
  // The sizes once the daemon lists the workspace's roadmaps; then stops it.
  std::map<std::string, std::pair<long, long>> sizes_then_stop(client::TeamClient& team,
                                                               Process& daemon,
                                                               const std::string& workspace) {
    std::map<std::string, std::pair<long, long>> out;
    for (int i = 0; i < 50 && out.empty(); ++i) {
      out = sizes(team, workspace);
      if (out.empty()) std::this_thread::sleep_for(100ms);
    }
    daemon.signal(SIGTERM);
    EXPECT_EQ(daemon.wait_for(10s), 0) << daemon.log();
    return out;
  }
  std::vector<fs::path> files(const std::string& suffix) {
    std::vector<fs::path> out;
    const fs::path d = dir_ / "state" / "roadmaps";
    if (!fs::exists(d)) return out;
    for (const auto& e : fs::directory_iterator(d)) {
      const std::string name = e.path().filename().string();
      if (name.size() >= suffix.size() &&
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        out.push_back(e.path());
    }
    return out;
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static void write(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
};

// Restart: the roadmaps load with the same sizes, and the same request then
// needs no growth: searched again (--no-plan-reuse) it returns the same plan,
// and with the plan memo the daemon answers it without a search.
TEST_F(Persistence, RestartLoadsTheRoadmapsWithTheSameSizes) {
  // The bundled Scenario I crossing of 16 robots (one growth cold with seed 4).
  Scenario sc = io::load_scenario(example("crossing-16.yaml"));
  sc.planner.seed = 4;
  std::map<std::string, std::pair<long, long>> before;
  Plan cold;
  {
    auto daemon = start_daemon_for(sc);
    client::TeamClient team;
    ASSERT_TRUE(team.wait_for_server(10s));
    auto status = plan_demo(team, sc);
    ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED);
    ASSERT_GE(status->roadmap_growths, 1);
    cold = msg::assemble_plan(team.plans(*status, 10s));
    expect_valid(sc, cold);
    before = sizes_then_stop(team, *daemon, sc.workspace.name);
  }
  ASSERT_FALSE(before.empty());
  ASSERT_EQ(files(".roadmap").size(), before.size());
  ASSERT_EQ(files(".memo").size(), 1u);  // the plan memo of the one workspace planned in
  for (const bool reuse : {false, true}) {
    SCOPED_TRACE(reuse ? "with the plan memo" : "--no-plan-reuse");
    auto daemon = start_daemon_for(
        sc, reuse ? std::vector<std::string>{} : std::vector<std::string>{"--no-plan-reuse"});
    client::TeamClient team;
    ASSERT_TRUE(team.wait_for_server(10s));
    EXPECT_EQ(sizes(team, sc.workspace.name), before) << daemon->log();
    auto status = plan_demo(team, sc);
    ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED);
    EXPECT_EQ(status->roadmap_growths, 0);
    const Plan warm = msg::assemble_plan(team.plans(*status, 10s));
    expect_valid(sc, warm);
    EXPECT_EQ(warm.stats.reused, reuse);  // RobotPlan.reused_plan
    expect_same_plan(cold, warm);
    EXPECT_NE(daemon->log().find("stored roadmaps loaded"), std::string::npos);
    EXPECT_EQ(daemon->log().find("the plan memo's") != std::string::npos, reuse) << daemon->log();
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait_for(10s), 0) << daemon->log();
  }
}

// Truncated, bit-flipped, empty, wrong-magic and wrong-version files are each
// quarantined with a log line, rebuilt, and the daemon keeps serving.
TEST_F(Persistence, DamagedSnapshotsAreQuarantinedAndTheDaemonServes) {
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  {
    auto daemon = start_daemon();
    client::TeamClient team;
    ASSERT_TRUE(team.wait_for_server(10s));
    ASSERT_TRUE(plan_demo(team, sc));
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait_for(10s), 0);
  }
  auto snapshots = files(".roadmap");
  ASSERT_FALSE(snapshots.empty());
  const fs::path victim = snapshots.front();
  const std::string good = read(victim);
  ASSERT_GT(good.size(), 100u);
  const std::vector<std::pair<std::string, std::function<std::string(std::string)>>> damages = {
      {"truncated", [](std::string b) { return b.substr(0, b.size() / 2); }},
      {"bit-flipped",
       [](std::string b) {
         b[b.size() * 2 / 3] ^= 0x10;
         return b;
       }},
      {"empty", [](std::string) { return std::string(); }},
      {"wrong magic",
       [](std::string b) {
         b[0] = 'X';
         return b;
       }},
      {"wrong version",
       [](std::string b) {
         b[8] = 99;
         return b;
       }},
  };
  for (const auto& [what, damage] : damages) {
    SCOPED_TRACE(what);
    for (const auto& f : files(".corrupt")) fs::remove(f);
    for (const auto& f : files(".prev")) fs::remove(f);  // no fallback: the damage must show
    write(victim, damage(good));
    auto daemon = start_daemon();
    client::TeamClient team;
    ASSERT_TRUE(team.wait_for_server(10s));
    auto status = plan_demo(team, sc);
    ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED) << daemon->log();
    expect_valid(sc, msg::assemble_plan(team.plans(*status, 10s)));
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait_for(10s), 0);
    const std::string log = daemon->log();
    EXPECT_NE(log.find("quarantined"), std::string::npos) << log;
    bool corrupt = false;
    for (const auto& e : fs::directory_iterator(dir_ / "state" / "roadmaps"))
      corrupt = corrupt || e.path().filename().string().find(".corrupt") != std::string::npos;
    EXPECT_TRUE(corrupt) << "no *.corrupt file";
    ASSERT_TRUE(fs::exists(victim)) << "rebuilt and saved again";
  }
}

// A full disk (RLIMIT_FSIZE on the daemon): the error is logged, the
// previous snapshot is intact, and planning goes on.
TEST_F(Persistence, FullDiskKeepsThePreviousSnapshotAndPlanningGoesOn) {
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  {
    auto daemon = start_daemon();
    client::TeamClient team;
    ASSERT_TRUE(team.wait_for_server(10s));
    ASSERT_TRUE(plan_demo(team, sc));
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait_for(10s), 0);
  }
  std::map<fs::path, std::string> saved;
  for (const auto& f : files(".roadmap")) saved[f] = read(f);
  ASSERT_FALSE(saved.empty());
  {
    auto daemon = start_daemon({}, true, 4096);  // no snapshot fits in 4 KiB
    client::TeamClient team;
    ASSERT_TRUE(team.wait_for_server(10s));
    // Other goals: the roadmaps gain start and goal vertices, so they change.
    Scenario other = sc;
    other.agents = {sc.agents[2], sc.agents[3]};  // the AGV and the drone, to new goals
    other.agents[0].goal << 8.0, 6.5, 0.0;
    other.agents[1].goal << 2.0, 2.0, 1.5, 0.0;
    auto status = team.wait(team.submit(request_from(other, 60)), 90s);
    ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED) << daemon->log();
    expect_valid(other, msg::assemble_plan(team.plans(*status, 10s)));
    Scenario back = sc;  // the way back: more roadmap changes to save
    for (Agent& a : back.agents) std::swap(a.start, a.goal);
    auto again = plan_demo(team, back);
    ASSERT_TRUE(again && again->state == mrmp_msg_STATE_SOLVED);
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait_for(10s), 0);
    EXPECT_NE(daemon->log().find("snapshot not saved"), std::string::npos) << daemon->log();
  }
  for (const auto& [path, bytes] : saved) EXPECT_EQ(read(path), bytes) << path;
  EXPECT_TRUE(files(".tmp").empty());
  // And the intact snapshots load.
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  EXPECT_EQ(daemon->log().find("quarantined"), std::string::npos);
  EXPECT_FALSE(sizes(team, sc.workspace.name).empty());
}

// SIGKILL at random moments while the daemon plans and saves: every restart
// loads a valid store (nothing quarantined) and serves. Whether a kill lands
// inside a write depends on timing, but these assertions hold wherever it
// lands; CrashPoint below places a kill inside each step of a write.
TEST_F(Persistence, SigkillAtRandomMomentsLeavesAValidStore) {
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  std::mt19937 rng(7);
  const int kills =
      std::getenv("MRMP_DAEMON_KILLS") ? std::atoi(std::getenv("MRMP_DAEMON_KILLS")) : 4;
  for (int k = 0; k < kills; ++k) {
    SCOPED_TRACE("kill " + std::to_string(k));
    auto daemon = start_daemon();
    client::TeamClient team;
    ASSERT_TRUE(team.wait_for_server(10s));
    EXPECT_EQ(daemon->log().find("quarantined"), std::string::npos) << daemon->log();
    Scenario s = sc;
    if (k % 2) {
      s.agents = {sc.agents[2], sc.agents[3]};
      for (Agent& a : s.agents) std::swap(a.start, a.goal);
    }
    msg::TeamRequest r = request_from(s, 60);
    const std::string id = team.submit(r);
    // Wait until the request finished (a save is under way) or a random moment.
    std::uniform_int_distribution<int> delay(0, 40);
    const int extra = delay(rng);
    team.wait(id, 60s);
    std::this_thread::sleep_for(std::chrono::milliseconds(extra));
    daemon->signal(SIGKILL);
    daemon->wait_for(5s);
  }
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  auto status = plan_demo(team, sc);
  ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED);
  expect_valid(sc, msg::assemble_plan(team.plans(*status, 10s)));
  EXPECT_EQ(daemon->log().find("quarantined"), std::string::npos) << daemon->log();
  EXPECT_TRUE(files(".corrupt").empty());
}

// The daemon killed by the store's test hook (MRMP_TEST_STORE_CRASH_POINT,
// common/store/README.md) at one step of its first snapshot or plan-memo write
// after a request. The kill happened there: the daemon died of SIGKILL, logged
// the hook's marker, and left the temporary file that step leaves. Every
// roadmap and the memo are then the old file or, once renamed in, the new one;
// the restarted daemon removes the temporary file, quarantines nothing, loads
// the memo with the old or the new number of plans, and plans.
class CrashPoint : public Persistence, public ::testing::WithParamInterface<std::string> {
 protected:
  // The hidden temporary files of writes in progress.
  std::vector<std::string> temporaries() {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_ / "state" / "roadmaps")) {
      const std::string name = e.path().filename().string();
      if (name[0] == '.' && name.find(".tmp.") != std::string::npos) out.push_back(name);
    }
    return out;
  }
  std::map<fs::path, std::string> contents(const std::string& suffix) {
    std::map<fs::path, std::string> out;
    for (const auto& f : files(suffix)) out[f] = read(f);
    return out;
  }
  // How many files of `now` differ from `before` (which has the same names).
  static int changed(const std::map<fs::path, std::string>& before,
                     const std::map<fs::path, std::string>& now) {
    EXPECT_EQ(now.size(), before.size());
    int n = 0;
    for (const auto& [path, bytes] : now) {
      auto it = before.find(path);
      EXPECT_NE(it, before.end()) << "a new file " << path;
      if (it != before.end() && it->second != bytes) ++n;
    }
    return n;
  }
};

TEST_P(CrashPoint, KillAtThisStepOfAWriteLeavesTheOldOrTheNewFiles) {
  const std::string point = GetParam();
  const bool memo = point.rfind("memo.", 0) == 0;
  const std::string stage = point.substr(point.find('.') + 1);
  const bool renamed_in = stage == "after_rename";
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  {
    auto daemon = start_daemon();
    client::TeamClient team;
    ASSERT_TRUE(team.wait_for_server(10s));
    auto status = plan_demo(team, sc);
    ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED) << daemon->log();
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait_for(60s), 0) << daemon->log();
  }
  const auto old_roadmaps = contents(".roadmap");
  const auto old_memo = contents(".memo");
  ASSERT_FALSE(old_roadmaps.empty());
  ASSERT_EQ(old_memo.size(), 1u);  // holding the one plan
  ASSERT_TRUE(temporaries().empty());

  // Other goals change the AGV's and the drone's roadmaps, and the memo gains
  // a plan; their writes follow the request (or a growth during it).
  {
    auto daemon = start_daemon({}, true, 0, {"MRMP_TEST_STORE_CRASH_POINT=" + point});
    client::TeamClient team;
    ASSERT_TRUE(team.wait_for_server(10s)) << daemon->log();
    Scenario other = sc;
    other.agents = {sc.agents[2], sc.agents[3]};
    other.agents[0].goal << 8.0, 6.5, 0.0;
    other.agents[1].goal << 2.0, 2.0, 1.5, 0.0;
    team.submit(request_from(other, 60));
    // A bound against hanging: the write comes when the request is planned.
    ASSERT_EQ(daemon->wait_for(120s), 128 + SIGKILL) << "the crash point was not reached\n"
                                                     << daemon->log();
    EXPECT_NE(daemon->log().find("mrmp_store: test crash point " + point +
                                 " reached (hit 1); raising SIGKILL"),
              std::string::npos)
        << daemon->log();
  }
  const std::vector<std::string> temps = temporaries();
  if (renamed_in) {
    EXPECT_TRUE(temps.empty()) << temps.front();
  } else {
    ASSERT_EQ(temps.size(), 1u);
    EXPECT_NE(temps[0].find(memo ? ".memo.tmp." : ".roadmap.tmp."), std::string::npos) << temps[0];
    const auto size = fs::file_size(dir_ / "state" / "roadmaps" / temps[0]);
    EXPECT_EQ(size == 0, stage == "opened") << temps[0] << ": " << size << " bytes";
  }
  // The killed write is the memo's, or the first snapshot's: the memo is
  // written after the request's roadmaps.
  const int memo_changed = changed(old_memo, contents(".memo"));
  const int roadmaps_changed = changed(old_roadmaps, contents(".roadmap"));
  EXPECT_EQ(memo_changed, memo && renamed_in ? 1 : 0);
  if (!memo) {
    EXPECT_EQ(roadmaps_changed, renamed_in ? 1 : 0);
  }
  EXPECT_TRUE(files(".corrupt").empty());

  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s)) << daemon->log();
  const std::string log = daemon->log();
  EXPECT_EQ(log.find("quarantined"), std::string::npos) << log;
  EXPECT_EQ(log.find("removed stale temporary file") != std::string::npos, !renamed_in) << log;
  EXPECT_TRUE(temporaries().empty());
  const std::string plans = memo && renamed_in ? "loaded 2 plans" : "loaded 1 plans";
  EXPECT_NE(log.find(plans + " of workspace '" + sc.workspace.name + "'"), std::string::npos)
      << log;
  EXPECT_EQ(sizes(team, sc.workspace.name).size(), old_roadmaps.size()) << log;
  auto status = plan_demo(team, sc);
  ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED) << daemon->log();
  expect_valid(sc, msg::assemble_plan(team.plans(*status, 10s)));
  EXPECT_TRUE(files(".corrupt").empty());
}

INSTANTIATE_TEST_SUITE_P(Store, CrashPoint,
                         ::testing::Values("snapshot.opened", "snapshot.half_written",
                                           "snapshot.before_fsync", "snapshot.before_rename",
                                           "snapshot.after_rename", "memo.opened",
                                           "memo.half_written", "memo.before_fsync",
                                           "memo.before_rename", "memo.after_rename"),
                         [](const auto& p) {
                           std::string name = p.param;
                           for (char& c : name) c = c == '.' ? '_' : c;
                           return name;
                         });

// Obstacles added to a workspace: the roadmaps are kept (revalidated, most
// vertices survive) and no plan collides with the new obstacle.
TEST_F(Persistence, ObstacleAddedKeepsMostVerticesAndPlansAvoidIt) {
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  auto first = plan_demo(team, sc);
  ASSERT_TRUE(first && first->state == mrmp_msg_STATE_SOLVED);
  std::map<std::string, std::pair<long, long>> before;
  for (int i = 0; i < 50 && before.empty(); ++i) {
    before = sizes(team, sc.workspace.name);
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_FALSE(before.empty());
  // The same workspace with a pillar where the shuttles' straight paths cross.
  fs::create_directories(dir_ / "ws" / "meshes");
  fs::copy_file(example("meshes/shelf.stl"), dir_ / "ws" / "meshes" / "shelf.stl");
  std::string doc = read(example("demo.yaml"));
  const std::string marker = "  obstacles:\n";
  ASSERT_NE(doc.find(marker), std::string::npos);
  doc.insert(doc.find(marker) + marker.size(),
             "    - {shape: box, size: [0.8, 0.8, 1.0], pose: {xyz: [3.0, 2.5, 0.5]}}\n");
  const fs::path changed = dir_ / "ws" / "demo.yaml";
  write(changed, doc);
  std::string out;
  ASSERT_EQ(cli({"workspace", "apply", changed.string()}, &out), 0) << out;
  const Scenario sc2 = io::load_scenario(changed.string());
  ASSERT_EQ(sc2.workspace.obstacles.size(), sc.workspace.obstacles.size() + 1);
  auto status = team.wait(team.submit(request_from(sc2, 60)), 90s);
  ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED) << daemon->log();
  const Plan plan = msg::assemble_plan(team.plans(*status, 10s));
  expect_valid(sc2, plan);  // validated against the new obstacle
  const std::string log = daemon->log();
  EXPECT_NE(log.find("revalidated"), std::string::npos) << log;
  // Most vertices survived revalidation: "kept K of N vertices" with K >= N / 2.
  const std::regex kept("revalidated: kept ([0-9]+) of ([0-9]+) vertices");
  int lines = 0;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), kept); it != std::sregex_iterator();
       ++it) {
    ++lines;
    const long k = std::stol((*it)[1]), n = std::stol((*it)[2]);
    EXPECT_GT(n, 0);
    EXPECT_GE(2 * k, n) << it->str();
    EXPECT_LT(k, n + 1);
  }
  EXPECT_EQ(lines, static_cast<int>(before.size())) << log;
}

// A lazy request (planner.lazy_edges) leaves unchecked edges in the
// workspace's roadmaps. They are stored unknown, so that the next daemon
// checks them when it loads the roadmaps: the edges that fail are dropped, and
// the same request then plans on checked roadmaps only.
TEST_F(Persistence, LazyEdgesAreStoredUncheckedAndCheckedOnLoad) {
  Scenario sc = io::load_scenario(example("demo.yaml"));
  sc.planner.lazy_edges = true;
  std::map<std::string, std::pair<long, long>> before;
  {
    auto daemon = start_daemon();
    client::TeamClient team;
    ASSERT_TRUE(team.wait_for_server(10s));
    const msg::TeamRequest r = request_from(sc, 60);
    ASSERT_TRUE(r.options.find("lazy_edges"));
    ASSERT_EQ(*r.options.find("lazy_edges"), "true");
    auto status = team.wait(team.submit(r), 90s);
    ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED) << daemon->log();
    expect_valid(sc, msg::assemble_plan(team.plans(*status, 10s)));
    before = sizes_then_stop(team, *daemon, sc.workspace.name);
  }
  ASSERT_FALSE(before.empty());
  // The same roadmaps built eagerly in process: the checked edges a lazy
  // roadmap keeps are among them, and the candidates that fail are not.
  Scenario eager_sc = sc;
  eager_sc.planner.lazy_edges = false;
  long eager_edges = 0, lazy_edges = 0;
  {
    Team eager(eager_sc);
    Termination stop(60, nullptr, nullptr);
    ASSERT_FALSE(eager.prepare(stop).has_value());
    std::set<const Prm*> seen;
    for (const TeamAgent& ta : eager.agents()) {
      if (seen.insert(ta.prm).second) eager_edges += ta.prm->roadmap().num_edges();
    }
  }
  for (const auto& [key, size] : before) lazy_edges += size.second;
  EXPECT_GT(lazy_edges, eager_edges) << "the lazy roadmaps hold no unchecked candidates";
  sc.planner.lazy_edges = false;
  auto daemon = start_daemon();
  client::TeamClient team;
  ASSERT_TRUE(team.wait_for_server(10s));
  const std::string log = daemon->log();
  EXPECT_NE(log.find("unchecked edges (a lazy roadmap)"), std::string::npos) << log;
  long loaded_edges = 0;
  const auto after = sizes(team, sc.workspace.name);
  ASSERT_EQ(after.size(), before.size()) << log;
  for (const auto& [key, size] : after) {
    EXPECT_EQ(size.first, before.at(key).first) << key;  // every vertex was checked
    EXPECT_LE(size.second, before.at(key).second) << key;
    loaded_edges += size.second;
  }
  EXPECT_LT(loaded_edges, lazy_edges) << "no unchecked edge failed its check on load";
  auto status = team.wait(team.submit(request_from(sc, 60)), 90s);
  ASSERT_TRUE(status && status->state == mrmp_msg_STATE_SOLVED) << daemon->log();
  expect_valid(sc, msg::assemble_plan(team.plans(*status, 10s)));
}

}  // namespace
}  // namespace mrmp
