// `mrmp bench soak` (issue 27): a long run of a real mrmpd under load, with
// bad input and SIGKILLs. Starts the daemon on its own state dir with the
// bundled workspaces, runs requests from many participants (TeamClients and
// RobotClients, one thread each) on a fixed schedule over the duration, kills
// the daemon at seeded random moments and restarts it on the same state dir,
// and checks: every request ends with a final status (a request in flight at
// a kill is sent again with the same id once the new daemon is live), every
// solved plan passes the independent validator, every bad request gets its
// error code, the daemon's RSS stays under a limit, and after each restart the
// daemon serves at least the roadmap vertices its snapshots on disk held at
// the kill. docs/soak.md defines each check and records a full run.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "bench_commands.h"
#include "bench_stats.h"
#include "daemon_link.h"
#include "mrmp/client/clients.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/core/team.h"
#include "mrmp/io/scenario_loader.h"
#include "mrmp/store/roadmap_persistence.h"
#include "mrmp/store/snapshot_store.h"

namespace mrmp::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

struct SoakArgs {
  std::string mrmpd, examples, out = "soak-out", csv, rss_csv;
  std::vector<std::string> workspaces = {"demo.yaml",     "crossing-8.yaml",    "crossing-16.yaml",
                                         "two-arms.yaml", "heterogeneous.yaml", "four-arms.yaml"};
  int requests = 1000;
  int participants = 20;
  int robots = -1;  // robot participants; -1: a quarter of the participants
  double duration = 600;
  double bad_fraction = 0.1;
  int kills = 3;
  uint64_t seed = 1;
  double time_limit = 30;  // of every good team request
  int workers = 2;
  int queue = 0;  // 0: participants + 8, so that no request is turned away busy
  double rss_period = 2.0;
  double rss_limit_mib = 1024;
  double request_timeout = 300;  // no final status this long after the last (re)send: unanswered
  double restart_timeout = 60;
  bool plots = false;
};

// ---------------------------------------------------------------- helpers --

double now_s(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

uint64_t mix(uint64_t a, uint64_t b) {
  uint64_t h = 1469598103934665603ULL;
  for (uint64_t x : {a, b}) {
    for (int k = 0; k < 8; ++k) h = (h ^ ((x >> (8 * k)) & 0xff)) * 1099511628211ULL;
  }
  return h;
}

fs::path self_exe() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : p;
}

// The source tree this binary was built from (as bench paper finds its script).
fs::path source_tree() {
  return fs::path(__FILE__).parent_path().parent_path().parent_path();
}

std::string find_examples(const std::string& given) {
  if (!given.empty()) return given;
  const fs::path exe = self_exe();
  for (const fs::path& c :
       {source_tree() / "examples", exe.parent_path().parent_path().parent_path() / "examples",
        fs::path("examples")}) {
    if (fs::exists(c / "demo.yaml")) return fs::absolute(c).lexically_normal().string();
  }
  return "examples";
}

std::string find_mrmpd(const std::string& given) {
  if (!given.empty()) return given;
  const fs::path exe = self_exe();
  const fs::path sibling = exe.parent_path().parent_path() / "server" / "mrmpd";
  if (!exe.empty() && fs::exists(sibling)) return sibling.string();
  if (const char* path = std::getenv("PATH")) {
    std::stringstream s(path);
    std::string dir;
    while (std::getline(s, dir, ':')) {
      const fs::path c = fs::path(dir) / "mrmpd";
      if (!dir.empty() && access(c.c_str(), X_OK) == 0) return c.string();
    }
  }
  return sibling.string();
}

// The VmRSS of `pid` in KiB, or -1.
long rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  }
  return -1;
}

std::string tail_of(const std::string& path, size_t lines) {
  std::ifstream in(path);
  std::vector<std::string> all;
  std::string line;
  while (std::getline(in, line)) all.push_back(line);
  std::string out;
  for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i)
    out += "    " + all[i] + "\n";
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// ------------------------------------------------------------ the daemon --

// One mrmpd process: started with fork/exec, its output in a log file.
struct DaemonRun {
  int run = 0;
  std::string server_id, log;
  pid_t pid = -1;        // -1 once it ended
  pid_t first_pid = -1;  // for the report
  double started_s = 0, live_s = -1, ended_s = -1;
  std::string ended;  // how it ended
  long rss_min_kib = -1, rss_max_kib = -1;
  int rss_samples = 0;
  long vertices_last = 0;
  uint64_t served_last = 0;
};

pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    // Not this process's DDS sockets (they are not close-on-exec).
    close_range(3, ~0U, 0);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return std::string("signal ") + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  return "status " + std::to_string(status);
}

// ------------------------------------------------------- the request mix --

// Bad requests, each with the error code the daemon must answer with.
enum BadKind {
  kBadRequestId,
  kBadAgentId,
  kUnknownWorkspace,
  kNonFiniteStart,
  kWrongDimension,
  kOversizeTeam,
  kTreeLimit,
  kImproveRounds,
  kSplitInterval,
  kSuboptimality,
  kTimeLimitHuge,
  kTimeLimitNegative,
  kUnknownModel,
  kUnknownAlgorithm,
  kUnknownObjective,
  kDuplicateAgent,
  kStartCollision,
  kEmptyTeam,
  kUnknownTeam,
  kUnknownRobot,
  kStartOutOfBounds,
  kGoalOutOfBounds,
  kBadKinds
};

struct BadSpec {
  const char* name;
  const char* code;
  bool needs_mobile;  // built on a mobile robot (bounds in workspace coordinates)
};

const BadSpec kBad[kBadKinds] = {
    {"request_id_escape", "invalid_identifier", false},
    {"agent_id_escape", "invalid_identifier", false},
    {"unknown_workspace", "unknown_workspace", false},
    {"non_finite_start", "non_finite", false},
    {"wrong_dimension", "wrong_dimension", false},
    {"oversize_team", "team_too_large", false},
    {"conflict_tree_limit", "invalid_option", false},
    {"improve_rounds", "invalid_option", false},
    {"split_interval", "invalid_option", false},
    {"suboptimality", "invalid_option", false},
    {"time_limit_huge", "time_limit_exceeded", false},
    {"time_limit_negative", "invalid_time_limit", false},
    {"unknown_model", "unknown_model", false},
    {"unknown_algorithm", "unknown_algorithm", false},
    {"unknown_objective", "unknown_objective", false},
    {"duplicate_agent", "duplicate_agent", false},
    {"start_collision", "start_collision", false},
    {"empty_team", "empty_team", false},
    {"unknown_team", "unknown_team", false},
    {"unknown_robot", "unknown_robot", false},
    {"start_out_of_bounds", "invalid_start", true},
    {"goal_out_of_bounds", "invalid_goal", true},
};

// The daemon's largest team (mrmpd --max-agents, default 128): one more is oversize.
constexpr int kDaemonMaxAgents = 128;

struct SoakWorkspace {
  std::string file;
  Scenario sc;
  bool has_mobile = false;
};

// What one scheduled request is: who sends it and whether it is bad.
struct Ticket {
  int index = 0;
  int participant = 0;
  bool robot = false;
  int bad = -1;  // BadKind, or -1 for a good request
};

// One line of the per-request CSV.
struct Record {
  int index = 0, participant = 0;
  bool robot = false;
  std::string workspace, request_id, kind, expected;
  std::string state, status, code, message;
  bool answered = false, ok = false;
  int resubmits = 0, silent_resends = 0, busy_retries = 0;
  double t_submit_s = 0, latency_ms = 0;
  int agents = 0;
  double cost = 0;
  int valid = -1;  // -1: no plan to validate; 0: a violation; 1: passed
  bool reused = false;
  int run_submit = 0, run_final = 0;
  std::string server;  // robot goals: the daemon whose plan answered
  std::string note;
};

// The gate between the participants and the daemon's restarts: closed from
// a kill until the new daemon is live (and the killed one is no longer).
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool ready = false;
  bool aborted = false;  // no daemon could be restarted: everyone stops
  int run = 0;
  Clock::time_point ready_since;

  // Waits until the gate is open; returns the daemon run, or -1 once aborted.
  int wait_ready() {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return ready || aborted; });
    return aborted ? -1 : run;
  }
  bool is_aborted() {
    std::lock_guard<std::mutex> lock(m);
    return aborted;
  }
  int current() {
    std::lock_guard<std::mutex> lock(m);
    return run;
  }
  bool is_ready() {
    std::lock_guard<std::mutex> lock(m);
    return ready;
  }
  double open_for_s() {
    std::lock_guard<std::mutex> lock(m);
    return ready ? std::chrono::duration<double>(Clock::now() - ready_since).count() : -1;
  }
};

// A robot's plan of an auto-mode batch, kept for validating the batch.
struct BatchPlans {
  std::string workspace;
  std::map<std::string, msg::RobotPlan> plans;  // robot -> plan
  std::map<std::string, Agent> agents;          // robot -> what it asked for
};

struct RobotSlot {
  int workspace = 0;
  Agent agent;               // id = the robot's id
  bool pair_second = false;  // publishes with the robot before it (same workspace)
};

class Soak {
 public:
  explicit Soak(SoakArgs a) : a_(std::move(a)) {}
  int run();

 private:
  // Setup
  bool load_workspaces();
  void plan_tickets();
  // Daemon
  bool start_daemon();
  bool wait_live(const std::string& server_id, const std::string& gone, double timeout_s);
  void restart(const std::string& why);
  void sample_status();
  void sampler_loop();
  // Participants
  void team_participant(int p);
  void robot_participant(int p, const RobotSlot& slot);
  msg::TeamRequest good_request(std::mt19937_64& rng, int p, int* ws_index, Scenario* vsc);
  msg::TeamRequest bad_request(BadKind kind, std::mt19937_64& rng, int p, int i, int* ws_index);
  void validate_team(const Scenario& vsc, const std::vector<msg::RobotPlan>& plans, Record* r);
  void record(Record r);
  // Report
  int report();
  void write_plot_script(const fs::path& path) const;

  SoakArgs a_;
  std::vector<SoakWorkspace> ws_;
  std::vector<Ticket> tickets_;
  std::vector<RobotSlot> robot_slots_;
  int robots_ = 0;
  fs::path out_, state_;
  std::string mrmpd_;
  Clock::time_point t0_;
  Gate gate_;

  std::unique_ptr<client::TeamClient> monitor_;  // the coordinator's: server_status
  std::mutex runs_mutex_;
  std::vector<DaemonRun> runs_;

  struct RssSample {
    double t_s;
    int run;
    pid_t pid;
    long kib;
    long vertices;
    uint64_t served;
    long soak_kib;  // this process (every participant), for comparison
  };
  std::vector<RssSample> rss_;  // under runs_mutex_
  std::atomic<long> vertices_now_{0};
  std::atomic<uint64_t> served_now_{0};
  std::map<std::string, std::map<std::string, long>> last_status_;  // ws -> key -> vertices
  std::atomic<bool> stop_sampler_{false};

  struct KillRecord {
    int number = 0;
    std::string why;
    double t_s = 0;
    int in_flight = 0;
    long snapshot_vertices = 0, reported_before = 0, reported_after = 0;
    int snapshot_roadmaps = 0, other_dt = 0;
    bool snapshot_errors = false;
    double restart_s = 0;
    bool ok = false;
    std::string detail;
  };
  std::vector<KillRecord> kills_;
  std::atomic<int> in_flight_{0};       // requests under way (sent, not yet recorded)
  std::atomic<int> awaiting_team_{0};   // team requests sent and not yet answered
  std::atomic<int> awaiting_robot_{0};  // robot goals published and not yet answered

  std::mutex results_mutex_;
  std::vector<Record> records_;
  std::map<std::pair<std::string, std::string>, BatchPlans> batches_;  // (server, request)
  std::atomic<int> done_{0};
  bool crashed_ = false;
  double final_elapsed_ = 0;
  double rss_drift_mib_ = 0;
  int kills_done_ = 0;
};

// ------------------------------------------------------------------ setup --

bool Soak::load_workspaces() {
  for (const std::string& f : a_.workspaces) {
    SoakWorkspace w;
    w.file = fs::path(f).is_absolute() ? f : (fs::path(a_.examples) / f).string();
    try {
      w.sc = io::load_scenario(w.file);
    } catch (const std::exception& e) {
      std::cerr << "mrmp bench soak: " << e.what() << "\n";
      return false;
    }
    if (w.sc.agents.empty()) {
      std::cerr << "mrmp bench soak: " << w.file << " has no agents to plan\n";
      return false;
    }
    for (const Agent& ag : w.sc.agents)
      w.has_mobile = w.has_mobile || w.sc.robot_models.at(ag.model)->is_mobile();
    ws_.push_back(std::move(w));
  }
  return !ws_.empty();
}

void Soak::plan_tickets() {
  const int P = a_.participants;
  robots_ = a_.robots >= 0 ? a_.robots : (P >= 2 ? std::max(1, P / 4) : 0);
  // Robot slots: distinct (workspace, agent) pairs, round robin over the
  // workspaces. Robots always go from the agent's start to its goal, so that
  // any set of them batched together is a valid team.
  std::vector<RobotSlot> slots;
  // Two robots per workspace in turn, so that pairs share a workspace and
  // publish together (one auto-mode batch of two).
  for (size_t k = 0;; k += 2) {
    bool any = false;
    for (size_t w = 0; w < ws_.size(); ++w) {
      for (size_t j = k; j < k + 2 && j < ws_[w].sc.agents.size(); ++j) {
        any = true;
        RobotSlot s;
        s.workspace = static_cast<int>(w);
        s.agent = ws_[w].sc.agents[j];
        s.pair_second = j == k + 1;
        slots.push_back(s);
      }
    }
    if (!any) break;
  }
  robots_ = std::min<int>(robots_, static_cast<int>(slots.size()));
  robots_ = std::min(robots_, P);
  for (int r = 0; r < robots_; ++r) {
    RobotSlot s = slots[static_cast<size_t>(r)];
    s.agent.id = "rb" + std::to_string(r) + "-" + s.agent.id;
    robot_slots_.push_back(s);
  }
  // Participant p < P - robots_ is a team participant; the rest are robots.
  // Participant p sends the tickets i with i % P == p.
  for (int i = 0; i < a_.requests; ++i) {
    Ticket t;
    t.index = i;
    t.participant = i % P;
    t.robot = t.participant >= P - robots_;
    tickets_.push_back(t);
  }
  std::vector<int> team_tickets;
  for (const Ticket& t : tickets_)
    if (!t.robot) team_tickets.push_back(t.index);
  std::mt19937_64 rng(mix(a_.seed, 0xbad));
  std::shuffle(team_tickets.begin(), team_tickets.end(), rng);
  const int bad = std::min<int>(static_cast<int>(std::lround(a_.bad_fraction * a_.requests)),
                                static_cast<int>(team_tickets.size()));
  // Every kind in turn, so that a short run still sees many of them.
  const int offset = static_cast<int>(rng() % kBadKinds);
  for (int k = 0; k < bad; ++k)
    tickets_[static_cast<size_t>(team_tickets[static_cast<size_t>(k)])].bad =
        (k + offset) % kBadKinds;
}

// ----------------------------------------------------------------- daemon --

bool Soak::start_daemon() {
  DaemonRun r;
  r.run = static_cast<int>(runs_.size()) + 1;
  r.server_id = "soak-run-" + std::to_string(r.run);
  r.log = (out_ / ("mrmpd-" + std::to_string(r.run) + ".log")).string();
  std::vector<std::string> argv = {mrmpd_,
                                   "--state-dir",
                                   state_.string(),
                                   "--server-id",
                                   r.server_id,
                                   "--workers",
                                   std::to_string(a_.workers),
                                   "--queue",
                                   std::to_string(a_.queue),
                                   "--log-level",
                                   "info"};
  for (const SoakWorkspace& w : ws_) {
    argv.push_back("--workspace");
    argv.push_back(w.file);
  }
  r.started_s = now_s(t0_);
  r.pid = spawn(argv, r.log);
  r.first_pid = r.pid;
  if (r.pid < 0) return false;
  std::lock_guard<std::mutex> lock(runs_mutex_);
  runs_.push_back(r);
  return true;
}

// Until `server_id` is live on mrmp/server_status with every workspace, and
// `gone` (the killed daemon) no longer is.
bool Soak::wait_live(const std::string& server_id, const std::string& gone, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(timeout_s));
  while (Clock::now() < end) {
    bool up = false, old = false;
    for (const msg::ServerStatus& s : monitor_->servers(milliseconds(200))) {
      if (s.server_id == server_id && s.workspaces.size() >= ws_.size()) up = true;
      if (!gone.empty() && s.server_id == gone) old = true;
    }
    if (up && !old) return true;
    std::this_thread::sleep_for(milliseconds(100));
    pid_t pid;
    {
      std::lock_guard<std::mutex> lock(runs_mutex_);
      pid = runs_.back().pid;
    }
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) {
      std::lock_guard<std::mutex> lock(runs_mutex_);
      runs_.back().ended = "died while starting: " + describe_exit(st);
      runs_.back().ended_s = now_s(t0_);
      runs_.back().pid = -1;
      return false;
    }
  }
  return false;
}

// The coordinator's view of the current daemon's server_status.
void Soak::sample_status() {
  std::string id;
  {
    std::lock_guard<std::mutex> lock(runs_mutex_);
    id = runs_.back().server_id;
  }
  for (const msg::ServerStatus& s : monitor_->servers(milliseconds(0))) {
    if (s.server_id != id) continue;
    long v = 0;
    std::map<std::string, std::map<std::string, long>> m;
    for (const msg::WorkspaceInfo& w : s.workspaces) {
      for (const msg::RoadmapInfo& r : w.roadmaps) {
        m[w.name][r.key] = r.vertices;
        v += r.vertices;
      }
    }
    last_status_ = std::move(m);
    vertices_now_.store(v);
    served_now_.store(s.requests_served);
    std::lock_guard<std::mutex> lock(runs_mutex_);
    runs_.back().vertices_last = v;
    runs_.back().served_last = s.requests_served;
  }
}

void Soak::sampler_loop() {
  auto next = Clock::now();
  while (!stop_sampler_.load()) {
    {
      std::lock_guard<std::mutex> lock(runs_mutex_);
      DaemonRun& r = runs_.back();
      if (r.pid > 0) {
        const long kib = rss_kib(r.pid);
        if (kib > 0) {
          rss_.push_back({now_s(t0_), r.run, r.pid, kib, vertices_now_.load(), served_now_.load(),
                          rss_kib(getpid())});
          r.rss_min_kib = r.rss_min_kib < 0 ? kib : std::min(r.rss_min_kib, kib);
          r.rss_max_kib = std::max(r.rss_max_kib, kib);
          ++r.rss_samples;
        }
      }
    }
    next +=
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(a_.rss_period));
    while (!stop_sampler_.load() && Clock::now() < next)
      std::this_thread::sleep_for(milliseconds(50));
  }
}

// SIGKILLs the daemon (or takes note that it died), reads the snapshots it
// left on disk, restarts it on the same state dir and checks that it serves
// at least their vertices.
void Soak::restart(const std::string& why) {
  KillRecord k;
  k.number = static_cast<int>(kills_.size()) + 1;
  k.why = why;
  std::string old_id;
  {
    std::lock_guard<std::mutex> lock(gate_.m);
    gate_.ready = false;
  }
  sample_status();
  for (const auto& [w, keys] : last_status_)
    for (const auto& [key, v] : keys) k.reported_before += v;
  k.in_flight = awaiting_team_.load() + awaiting_robot_.load();
  k.t_s = now_s(t0_);
  {
    std::lock_guard<std::mutex> lock(runs_mutex_);
    DaemonRun& r = runs_.back();
    old_id = r.server_id;
    if (r.pid > 0) {
      kill(r.pid, SIGKILL);
      int st = 0;
      waitpid(r.pid, &st, 0);
      r.ended = why == "kill" ? "SIGKILL (soak)" : r.ended;
      r.pid = -1;
    }
    r.ended_s = k.t_s;
  }
  // The snapshots on disk at the kill: nothing writes them until the restart.
  // Each one at the workspace's time step is preloaded by the new daemon; it
  // must serve at least as many vertices under the matching roadmap key.
  struct Expect {
    std::string ws, key, store_key;
    long vertices;
  };
  std::vector<Expect> expect;
  try {
    store::SnapshotStore st(state_ / "roadmaps");
    for (const store::StoredRoadmapInfo& info : st.list()) {
      if (!info.error.empty()) {
        k.snapshot_errors = true;
        k.detail += "snapshot " + info.key + " does not decode: " + info.error + "; ";
        continue;
      }
      const SoakWorkspace* w = nullptr;
      for (const SoakWorkspace& c : ws_)
        if (c.sc.workspace.name == info.owner.workspace) w = &c;
      if (!w) continue;
      const double dt = w->sc.planner.time_step;
      auto model = w->sc.robot_models.find(info.owner.model);
      if (model == w->sc.robot_models.end() || store::persistence_key(info.owner, dt) != info.key) {
        ++k.other_dt;
        continue;
      }
      Agent ag;
      ag.model = info.owner.model;
      ag.base = info.owner.mounting;
      expect.push_back({info.owner.workspace, roadmap_key(ag, *model->second, dt), info.key,
                        static_cast<long>(info.vertices)});
      k.snapshot_vertices += info.vertices;
      ++k.snapshot_roadmaps;
    }
  } catch (const std::exception& e) {
    k.detail += std::string("cannot read the snapshot store: ") + e.what() + "; ";
    k.snapshot_errors = true;
  }
  const auto t_restart = Clock::now();
  bool live = start_daemon();
  std::string new_id;
  {
    std::lock_guard<std::mutex> lock(runs_mutex_);
    new_id = runs_.back().server_id;
  }
  live = live && wait_live(new_id, old_id, a_.restart_timeout);
  k.restart_s = std::chrono::duration<double>(Clock::now() - t_restart).count();
  if (!live) {
    std::string ended;
    {
      std::lock_guard<std::mutex> lock(runs_mutex_);
      ended = runs_.back().ended;
    }
    k.detail += "the restarted daemon was not live within " +
                std::to_string(static_cast<int>(a_.restart_timeout)) + " s" +
                (ended.empty() ? "" : " (" + ended + ")") + "; ";
    kills_.push_back(k);
    crashed_ = true;
    return;
  }
  {
    std::lock_guard<std::mutex> lock(runs_mutex_);
    runs_.back().live_s = now_s(t0_);
  }
  {
    std::lock_guard<std::mutex> lock(gate_.m);
    gate_.ready = true;
    gate_.run = static_cast<int>(runs_.size());
    gate_.ready_since = Clock::now();
  }
  gate_.cv.notify_all();
  // The check: every expected roadmap at least as large, within 30 s (the
  // daemon preloads them before it serves, so the first status should do).
  const auto end = Clock::now() + std::chrono::seconds(30);
  std::vector<std::string> short_of;
  for (;;) {
    sample_status();
    short_of.clear();
    k.reported_after = 0;
    for (const Expect& e : expect) {
      long got = -1;
      auto w = last_status_.find(e.ws);
      if (w != last_status_.end()) {
        auto r = w->second.find(e.key);
        if (r != w->second.end()) got = r->second;
      }
      k.reported_after += std::max(got, 0L);
      if (got < e.vertices) {
        short_of.push_back(e.ws + "/" + e.key + ": " + std::to_string(got) + " < " +
                           std::to_string(e.vertices) + " on disk");
      }
    }
    if (short_of.empty() || Clock::now() > end) break;
    std::this_thread::sleep_for(milliseconds(500));
  }
  for (const std::string& s : short_of) k.detail += s + "; ";
  k.ok = short_of.empty() && !k.snapshot_errors;
  kills_.push_back(k);
}

// ----------------------------------------------------------- participants --

void Soak::record(Record r) {
  std::lock_guard<std::mutex> lock(results_mutex_);
  records_.push_back(std::move(r));
  const int n = static_cast<int>(records_.size());
  const int step = std::max(1, a_.requests / 10);
  if (n % step == 0 || n == a_.requests) {
    std::fprintf(stderr, "mrmp bench soak: %d/%d requests answered (%.0f s)\n", n, a_.requests,
                 now_s(t0_));
  }
}

// A team of a random non-empty subset of a workspace's agents, all forwards
// or all backwards (start and goal swapped), so that starts and goals stay
// apart; ids renamed per participant; a small seed range so that some
// requests repeat (the plan memo) and most do not.
msg::TeamRequest Soak::good_request(std::mt19937_64& rng, int p, int* ws_index, Scenario* vsc) {
  *ws_index = static_cast<int>(rng() % ws_.size());
  const SoakWorkspace& w = ws_[static_cast<size_t>(*ws_index)];
  Scenario sc = w.sc;
  std::vector<Agent> agents = sc.agents;
  std::shuffle(agents.begin(), agents.end(), rng);
  const size_t n = 1 + rng() % agents.size();
  agents.resize(n);
  const bool backwards = rng() % 2 == 1;
  for (Agent& ag : agents) {
    ag.id = ag.id + ".p" + std::to_string(p);
    if (backwards) std::swap(ag.start, ag.goal);
  }
  sc.agents = agents;
  msg::TeamRequest r = msg::team_request_for(sc);
  r.options.set("time_limit", a_.time_limit);
  if (rng() % 4 == 0) r.options.set("objective", "makespan");
  *vsc = sc;
  return r;
}

msg::TeamRequest Soak::bad_request(BadKind kind, std::mt19937_64& rng, int p, int i,
                                   int* ws_index) {
  std::vector<int> choices;
  for (size_t k = 0; k < ws_.size(); ++k)
    if (!kBad[kind].needs_mobile || ws_[k].has_mobile) choices.push_back(static_cast<int>(k));
  if (choices.empty()) choices.push_back(0);
  *ws_index = choices[rng() % choices.size()];
  const SoakWorkspace& w = ws_[static_cast<size_t>(*ws_index)];
  Scenario sc = w.sc;
  // One agent (a mobile one when the kind needs it), renamed.
  std::vector<Agent> pool;
  for (const Agent& ag : sc.agents)
    if (!kBad[kind].needs_mobile || sc.robot_models.at(ag.model)->is_mobile()) pool.push_back(ag);
  Agent ag = pool[rng() % pool.size()];
  ag.id = ag.id + ".p" + std::to_string(p);
  sc.agents = {ag};
  const std::string tag = std::to_string(p) + "-" + std::to_string(i);
  switch (kind) {
    case kDuplicateAgent:
      sc.agents.push_back(ag);
      break;
    case kStartCollision: {
      Agent twin = ag;
      twin.id = ag.id + "-twin";
      sc.agents.push_back(twin);
      break;
    }
    case kOversizeTeam: {
      sc.agents.clear();
      for (int k = 0; k <= kDaemonMaxAgents; ++k) {
        Agent c = ag;
        c.id = "o" + std::to_string(k);
        sc.agents.push_back(c);
      }
      break;
    }
    case kNonFiniteStart:
      sc.agents[0].start[0] = std::numeric_limits<double>::quiet_NaN();
      break;
    case kWrongDimension: {
      Config q(sc.agents[0].start.size() + 1);
      q.head(sc.agents[0].start.size()) = sc.agents[0].start;
      q[q.size() - 1] = 0.5;
      sc.agents[0].start = q;
      break;
    }
    case kStartOutOfBounds:
      sc.agents[0].start[0] = sc.workspace.bounds.max.x() + 100.0;
      break;
    case kGoalOutOfBounds:
      sc.agents[0].goal[0] = sc.workspace.bounds.max.x() + 100.0;
      break;
    default:
      break;
  }
  msg::TeamRequest r = msg::team_request_for(sc);
  r.options.set("time_limit", a_.time_limit);
  r.request_id = "soak-bad-" + tag;
  switch (kind) {
    case kBadRequestId:
      r.request_id = "../soak-" + tag;
      break;
    case kBadAgentId:
      r.agents[0].id = "../x" + tag;
      break;
    case kUnknownWorkspace:
      r.workspace = "no-such-workspace-" + tag;
      break;
    case kTreeLimit:
      r.options.set("conflict_tree_limit", 2000000000);
      break;
    case kImproveRounds:
      r.options.set("mode", "focal");
      r.options.set("focal.improve_rounds", 100000);
      break;
    case kSplitInterval:
      r.options.set("mode", "focal");
      r.options.set("experimental.split_interval", 1 << 30);
      break;
    case kSuboptimality:
      r.options.set("mode", "focal");
      r.options.set("focal.suboptimality", 0.5);
      break;
    case kTimeLimitHuge:
      r.options.set("time_limit", 1e9);
      break;
    case kTimeLimitNegative:
      r.options.set("time_limit", -5);
      break;
    case kUnknownModel:
      r.agents[0].model = "no-such-model";
      break;
    case kUnknownAlgorithm:
      r.options.set("algorithm", "no-such-algorithm");
      break;
    case kUnknownObjective:
      r.options.set("objective", "no-such-objective");
      break;
    case kEmptyTeam:
      r.agents.clear();
      break;
    case kUnknownTeam:
      r.agents.clear();
      r.team_id = "no-such-team-" + tag;
      break;
    case kUnknownRobot:
      r.agents.clear();
      r.agents.push_back(msg::AgentSpec{"ghost-" + tag, true, "", std::nullopt, {}, {}});
      break;
    default:
      break;
  }
  return r;
}

void Soak::validate_team(const Scenario& vsc, const std::vector<msg::RobotPlan>& plans, Record* r) {
  Plan plan = msg::assemble_plan(plans);
  r->cost = plan.cost;
  r->reused = plan.stats.reused;
  if (plan.status != Status::kSolved || plan.agents.size() != vsc.agents.size()) {
    r->valid = 0;
    r->note = "plans do not match the solved status";
    return;
  }
  try {
    const ValidationReport rep = validate_plan(vsc, plan);
    if (rep.violation) {
      r->valid = 0;
      r->note = "VIOLATION " + rep.violation->message;
    } else if (rep.samples <= 0 || plan.lower_bound > plan.cost + 1e-9) {
      r->valid = 0;
      r->note = rep.samples <= 0 ? "the validator sampled nothing" : "lower bound above the cost";
    } else {
      r->valid = 1;
    }
  } catch (const std::exception& e) {
    r->valid = 0;
    r->note = std::string("validator: ") + e.what();
  }
}

void Soak::team_participant(int p) {
  client::TeamClient team("soak-team-" + std::to_string(p));
  const double period = a_.duration / a_.requests;
  const auto start = t0_;
  for (const Ticket& t : tickets_) {
    if (t.participant != p) continue;
    if (gate_.is_aborted()) break;
    std::this_thread::sleep_until(start +
                                  std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(period * (t.index + 1))));
    std::mt19937_64 rng(mix(a_.seed, static_cast<uint64_t>(t.index)));
    Record r;
    r.index = t.index;
    r.participant = p;
    int wi = 0;
    Scenario vsc;
    msg::TeamRequest req;
    if (t.bad >= 0) {
      req = bad_request(static_cast<BadKind>(t.bad), rng, p, t.index, &wi);
      r.kind = kBad[t.bad].name;
      r.expected = kBad[t.bad].code;
    } else {
      req = good_request(rng, p, &wi, &vsc);
      req.request_id = "soak-" + std::to_string(p) + "-" + std::to_string(t.index);
      r.kind = "good";
      r.expected = "solved";
    }
    r.workspace = req.workspace;
    r.request_id = req.request_id;
    r.agents = static_cast<int>(req.agents.size());
    in_flight_.fetch_add(1);
    r.t_submit_s = now_s(t0_);
    const auto t_first = Clock::now();
    std::optional<msg::RequestStatus> final_status;
    // Sends (or sends again) the request once the gate is open; returns the run it went to.
    auto send = [&]() {
      for (;;) {
        const int run = gate_.wait_ready();
        if (run < 0) return run;
        try {
          team.submit(req, milliseconds(20000));
          return run;
        } catch (const std::exception&) {
          std::this_thread::sleep_for(milliseconds(500));
        }
      }
    };
    for (int attempt = 0;; ++attempt) {
      awaiting_team_.fetch_add(1);
      int run = send();
      if (attempt == 0) r.run_submit = run;
      auto t_sent = Clock::now();
      bool acknowledged = false;
      while (!gate_.is_aborted()) {
        auto s = team.wait(req.request_id, milliseconds(250),
                           [&](const msg::RequestStatus&) { acknowledged = true; });
        if (s) {
          final_status = s;
          break;
        }
        const double waited = std::chrono::duration<double>(Clock::now() - t_sent).count();
        if (gate_.current() != run) {
          // The daemon was killed (or died) after this request went out: send
          // it again, with the same id, once the new daemon is live.
          ++r.resubmits;
          run = send();
          t_sent = Clock::now();
          acknowledged = false;
          continue;
        }
        if (!acknowledged && waited > 15 && gate_.is_ready()) {
          // Not even `queued` from a live daemon: the request was lost.
          ++r.silent_resends;
          run = send();
          t_sent = Clock::now();
          continue;
        }
        if (waited > a_.request_timeout) break;
      }
      awaiting_team_.fetch_sub(1);
      if (!final_status) break;
      // Busy (queue full): a good request is retried under a new id.
      if (t.bad < 0 && final_status->status == mrmp_msg_STATUS_BUSY && r.busy_retries < 20) {
        ++r.busy_retries;
        std::this_thread::sleep_for(milliseconds(1000));
        req.request_id = "soak-" + std::to_string(p) + "-" + std::to_string(t.index) + "-b" +
                         std::to_string(r.busy_retries);
        r.request_id = req.request_id;
        final_status.reset();
        continue;
      }
      if (final_status->state == mrmp_msg_STATE_SOLVED) {
        auto plans = team.plans(*final_status, milliseconds(10000));
        if (plans.size() != final_status->robots.size() && gate_.current() != run) {
          // The plans went down with the daemon: ask the new one.
          ++r.resubmits;
          send();
          plans = team.plans(*final_status, milliseconds(60000));
        }
        r.latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_first).count();
        if (plans.size() != final_status->robots.size() || plans.empty()) {
          r.valid = 0;
          r.note = "solved, but " + std::to_string(plans.size()) + " of " +
                   std::to_string(final_status->robots.size()) + " plans arrived";
        } else {
          validate_team(vsc, plans, &r);
        }
      }
      break;
    }
    if (r.latency_ms == 0)
      r.latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_first).count();
    in_flight_.fetch_sub(1);
    r.run_final = gate_.current();
    if (final_status) {
      r.answered = true;
      r.state = msg::to_string(final_status->state);
      r.status = msg::to_string(final_status->status);
      r.code = final_status->error_code;
      r.message = final_status->message;
      if (t.bad >= 0) {
        r.ok = final_status->state == mrmp_msg_STATE_FAILED && r.code == r.expected;
      } else {
        // A good request is solved (and validates) or runs out of time.
        r.ok = (final_status->state == mrmp_msg_STATE_SOLVED && r.valid == 1) ||
               final_status->status == mrmp_msg_STATUS_TIMEOUT;
      }
    } else {
      r.note = "no final status within " + std::to_string(static_cast<int>(a_.request_timeout)) +
               " s of the last send";
    }
    record(std::move(r));
  }
  done_.fetch_add(1);
}

void Soak::robot_participant(int p, const RobotSlot& slot) {
  const SoakWorkspace& w = ws_[static_cast<size_t>(slot.workspace)];
  const Agent& ag = slot.agent;
  const bool arm = !w.sc.robot_models.at(ag.model)->is_mobile();
  client::RobotClient robot(w.sc.workspace.name, ag.id);
  robot.wait_for_daemon(milliseconds(30000));
  const double period = a_.duration / a_.requests;
  uint64_t last_revision = 0;
  uint32_t expect_sequence = 0;  // 0: not known yet (the first goal's is random)
  for (const Ticket& t : tickets_) {
    if (t.participant != p) continue;
    if (gate_.is_aborted()) break;
    // The second robot of a pair publishes at its partner's moment (the
    // ticket before), within the daemon's batching window.
    const bool with_partner = slot.pair_second && p > 0 && tickets_.size() > 1;
    const double at = period * (t.index + (with_partner ? 0 : 1));
    std::this_thread::sleep_until(
        t0_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(at)));
    Record r;
    r.index = t.index;
    r.participant = p;
    r.robot = true;
    r.workspace = w.sc.workspace.name;
    r.request_id = "goal:" + ag.id;
    r.kind = "robot_goal";
    r.expected = "solved";
    r.agents = 1;
    in_flight_.fetch_add(1);
    int run = gate_.wait_ready();
    r.run_submit = run;
    r.t_submit_s = now_s(t0_);
    const auto t_first = Clock::now();
    auto publish = [&] {
      robot.publish_goal(ag.model, ag.start, ag.goal, "",
                         arm ? std::optional<Pose>(ag.base) : std::nullopt);
      if (expect_sequence != 0 && ++expect_sequence == 0) ++expect_sequence;
    };
    awaiting_robot_.fetch_add(1);
    publish();
    auto t_sent = Clock::now();
    std::optional<msg::RobotPlan> plan;
    while (!gate_.is_aborted()) {
      auto got = robot.wait_for_plan(milliseconds(250), last_revision);
      if (got) {
        last_revision = got->plan_revision;
        if (expect_sequence == 0 || got->goal_sequence == expect_sequence) {
          plan = got;
          break;
        }
      }
      const double waited = std::chrono::duration<double>(Clock::now() - t_sent).count();
      if (gate_.current() != run) {
        // The goal is TRANSIENT_LOCAL: the restarted daemon reads it again and
        // plans it. Only if no plan comes within a grace period is it published again.
        const double open = gate_.open_for_s();
        if (open > a_.time_limit + 15) {
          ++r.resubmits;
          run = gate_.wait_ready();
          publish();
          t_sent = Clock::now();
        }
        continue;
      }
      if (waited > a_.request_timeout) break;
    }
    awaiting_robot_.fetch_sub(1);
    if (plan) expect_sequence = plan->goal_sequence;
    r.latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_first).count();
    in_flight_.fetch_sub(1);
    r.run_final = gate_.current();
    if (plan) {
      r.answered = true;
      r.request_id = plan->request_id;
      r.server = plan->server_id;
      r.status = msg::to_string(plan->status);
      r.state = plan->status == mrmp_msg_STATUS_SOLVED ? "solved" : "failed";
      r.cost = plan->team_cost;
      r.reused = plan->reused_plan;
      r.ok = plan->status == mrmp_msg_STATUS_SOLVED || plan->status == mrmp_msg_STATUS_TIMEOUT;
      r.note = "batch of " + std::to_string(plan->team.size());
      if (plan->status == mrmp_msg_STATUS_SOLVED) {
        r.valid = -2;  // validated with its batch, below
        std::lock_guard<std::mutex> lock(results_mutex_);
        BatchPlans& b = batches_[{plan->server_id, plan->request_id}];
        b.workspace = w.sc.workspace.name;
        b.plans[ag.id] = *plan;
        b.agents[ag.id] = ag;
      }
    } else {
      r.note = "no plan within " + std::to_string(static_cast<int>(a_.request_timeout)) + " s";
    }
    record(std::move(r));
  }
  done_.fetch_add(1);
}

// ---------------------------------------------------------------- the run --

int Soak::run() {
  if (a_.requests < 1 || a_.participants < 1 || !(a_.duration > 0) || a_.kills < 0 ||
      !(a_.bad_fraction >= 0 && a_.bad_fraction <= 0.5) || !(a_.rss_period > 0)) {
    std::cerr << "mrmp bench soak: need --requests >= 1, --participants >= 1, --duration > 0, "
                 "--kills >= 0, --bad-fraction in [0, 0.5]\n";
    return kExitBadInput;
  }
  a_.examples = find_examples(a_.examples);
  mrmpd_ = find_mrmpd(a_.mrmpd);
  if (access(mrmpd_.c_str(), X_OK) != 0) {
    std::cerr << "mrmp bench soak: no mrmpd at " << mrmpd_ << " (give --mrmpd)\n";
    return kExitBadInput;
  }
  if (!load_workspaces()) return kExitBadInput;
  if (a_.queue <= 0) a_.queue = a_.participants + 8;
  // DDS: the loopback profile with a domain and tag of this run's own, unless given.
  if (!std::getenv("CYCLONEDDS_URI")) {
    fs::path xml = fs::path(a_.examples).parent_path() / "deploy" / "cyclonedds-loopback.xml";
    if (!fs::exists(xml)) xml = source_tree() / "deploy" / "cyclonedds-loopback.xml";
    if (!fs::exists(xml)) {
      std::cerr << "mrmp bench soak: CYCLONEDDS_URI is unset and no deploy/cyclonedds-loopback.xml "
                   "was found; set CYCLONEDDS_URI\n";
      return kExitBadInput;
    }
    setenv("CYCLONEDDS_URI", ("file://" + fs::absolute(xml).string()).c_str(), 1);
  }
  if (!std::getenv("MRMP_DDS_DOMAIN"))
    setenv("MRMP_DDS_DOMAIN", std::to_string(221 + getpid() % 10).c_str(), 1);
  if (!std::getenv("MRMP_DDS_TAG"))
    setenv("MRMP_DDS_TAG", ("mrmp-soak-" + std::to_string(getpid())).c_str(), 1);
  check_dds_environment();

  out_ = fs::absolute(a_.out);
  state_ = out_ / "state";
  std::error_code ec;
  fs::remove_all(state_, ec);
  fs::create_directories(state_);
  if (a_.csv.empty()) a_.csv = (out_ / "requests.csv").string();
  if (a_.rss_csv.empty()) a_.rss_csv = (out_ / "rss.csv").string();
  plan_tickets();

  // Kill moments: one in each of K equal slots of [0.15, 0.85] of the duration.
  std::vector<double> kill_at;
  {
    std::mt19937_64 rng(mix(a_.seed, 0x4b111));
    std::uniform_real_distribution<double> u(0.1, 0.9);
    const double span = 0.7 * a_.duration / std::max(1, a_.kills);
    for (int k = 0; k < a_.kills; ++k) kill_at.push_back(0.15 * a_.duration + span * (k + u(rng)));
  }

  std::printf(
      "mrmp bench soak: %d requests (%.0f%% bad) from %d participants (%d team, %d robot) over "
      "%.0f s, %d kills, seed %llu\n  mrmpd %s, state dir %s, DDS %s domain %s tag %s\n",
      a_.requests, 100 * a_.bad_fraction, a_.participants, a_.participants - robots_, robots_,
      a_.duration, a_.kills, static_cast<unsigned long long>(a_.seed), mrmpd_.c_str(),
      state_.c_str(), std::getenv("CYCLONEDDS_URI"), std::getenv("MRMP_DDS_DOMAIN"),
      std::getenv("MRMP_DDS_TAG"));
  std::fflush(stdout);

  t0_ = Clock::now();
  monitor_ = std::make_unique<client::TeamClient>("soak-monitor");
  if (!start_daemon() || !wait_live("soak-run-1", "", a_.restart_timeout)) {
    std::cerr << "mrmp bench soak: the daemon did not come up; its log:\n"
              << tail_of(runs_.empty() ? "" : runs_.back().log, 30);
    if (!runs_.empty() && runs_.back().pid > 0) {
      kill(runs_.back().pid, SIGKILL);
      waitpid(runs_.back().pid, nullptr, 0);
    }
    return kExitNoDaemon;
  }
  // Time 0: the first daemon is live; the request schedule starts here.
  const auto live_offset = Clock::now() - t0_;
  t0_ = Clock::now();
  {
    std::lock_guard<std::mutex> lock(runs_mutex_);
    runs_.back().started_s = -std::chrono::duration<double>(live_offset).count();
    runs_.back().live_s = 0;
  }
  {
    std::lock_guard<std::mutex> lock(gate_.m);
    gate_.ready = true;
    gate_.run = 1;
    gate_.ready_since = Clock::now();
  }
  std::thread sampler([this] { sampler_loop(); });
  std::vector<std::thread> threads;
  for (int p = 0; p < a_.participants; ++p) {
    const int robot = p - (a_.participants - robots_);
    if (robot >= 0) {
      threads.emplace_back(
          [this, p, robot] { robot_participant(p, robot_slots_[static_cast<size_t>(robot)]); });
    } else {
      threads.emplace_back([this, p] { team_participant(p); });
    }
  }
  // The coordinator: kills on schedule, notices a daemon that died, samples server_status.
  size_t next_kill = 0;
  int failed_restarts = 0;
  auto next_sample = Clock::now();
  while (done_.load() < a_.participants) {
    std::this_thread::sleep_for(milliseconds(100));
    if (Clock::now() >= next_sample) {
      sample_status();
      next_sample = Clock::now() + milliseconds(static_cast<long>(a_.rss_period * 1000));
    }
    pid_t pid;
    {
      std::lock_guard<std::mutex> lock(runs_mutex_);
      pid = runs_.back().pid;
    }
    int st = 0;
    if (pid > 0 && waitpid(pid, &st, WNOHANG) == pid) {
      {
        std::lock_guard<std::mutex> lock(runs_mutex_);
        runs_.back().ended = "DIED: " + describe_exit(st);
        runs_.back().pid = -1;
      }
      crashed_ = true;
      std::fprintf(stderr, "mrmp bench soak: the daemon died (%s) at %.1f s; restarting\n",
                   describe_exit(st).c_str(), now_s(t0_));
      restart("died");
      continue;
    }
    if (pid <= 0 || !gate_.is_ready()) {
      // A restart that did not come up: try again, twice, then give up.
      if (++failed_restarts > 2) {
        std::fprintf(stderr, "mrmp bench soak: no daemon could be restarted; stopping\n");
        {
          std::lock_guard<std::mutex> lock(gate_.m);
          gate_.aborted = true;
        }
        gate_.cv.notify_all();
        break;
      }
      restart("restart failed");
      continue;
    }
    failed_restarts = 0;
    if (next_kill < kill_at.size() && now_s(t0_) >= kill_at[next_kill]) {
      // From the random moment on, the first instant at which a team request
      // awaits its answer (at most 10 s later), so that the kill catches one.
      const auto until = Clock::now() + std::chrono::seconds(10);
      while (awaiting_team_.load() == 0 && Clock::now() < until)
        std::this_thread::sleep_for(std::chrono::microseconds(500));
      std::fprintf(stderr,
                   "mrmp bench soak: SIGKILL %zu/%zu at %.1f s (%d team requests and %d robot "
                   "goals awaiting answers)\n",
                   next_kill + 1, kill_at.size(), now_s(t0_), awaiting_team_.load(),
                   awaiting_robot_.load());
      restart("kill");
      ++next_kill;
    }
  }
  for (std::thread& t : threads) t.join();
  const double elapsed = now_s(t0_);
  sample_status();
  // The end: SIGTERM, which must exit 0.
  {
    std::unique_lock<std::mutex> lock(runs_mutex_);
    DaemonRun& r = runs_.back();
    const pid_t pid = r.pid;
    lock.unlock();
    std::string how = "not running";
    if (pid > 0) {
      kill(pid, SIGTERM);
      int st = 0;
      const auto end = Clock::now() + std::chrono::seconds(60);
      pid_t w = 0;
      while ((w = waitpid(pid, &st, WNOHANG)) == 0 && Clock::now() < end)
        std::this_thread::sleep_for(milliseconds(50));
      if (w == pid) {
        how = "SIGTERM: " + describe_exit(st);
      } else {
        kill(pid, SIGKILL);
        waitpid(pid, &st, 0);
        how = "SIGTERM: still running after 60 s (killed)";
      }
    }
    lock.lock();
    if (r.ended.empty()) r.ended = how;
    r.ended_s = now_s(t0_);
    r.pid = -1;
  }
  stop_sampler_.store(true);
  sampler.join();
  monitor_.reset();
  std::printf("  ran %.1f s (from the first daemon live to the last answer)\n", elapsed);
  final_elapsed_ = elapsed;
  kills_done_ = static_cast<int>(next_kill);
  return report();
}

// ----------------------------------------------------------------- report --

void Soak::write_plot_script(const fs::path& path) const {
  std::ofstream f(path);
  f << R"PY(#!/usr/bin/python3
"""RSS of mrmpd over a `mrmp bench soak` run, the kills marked.
Usage: /usr/bin/python3 plot_rss.py RSS_CSV KILLS_CSV OUT_PNG (written by mrmp bench soak)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rss_csv, kills_csv, out = sys.argv[1:4]
rows = list(csv.DictReader(open(rss_csv)))
kills = list(csv.DictReader(open(kills_csv)))
fig, ax = plt.subplots(figsize=(11, 4.8))
runs = sorted({int(r["run"]) for r in rows})
for k in runs:
    xs = [float(r["t_s"]) for r in rows if int(r["run"]) == k]
    ys = [float(r["rss_mib"]) for r in rows if int(r["run"]) == k]
    ax.plot(xs, ys, "-", color="tab:blue", lw=1.4, label="mrmpd RSS (VmRSS)" if k == runs[0] else None)
    if xs:
        ax.annotate("run %d" % k, (xs[0], ys[0]), textcoords="offset points", xytext=(3, 6), fontsize=8)
ax2 = ax.twinx()
ax2.plot([float(r["t_s"]) for r in rows], [float(r["roadmap_vertices"]) for r in rows], ":",
         color="tab:green", lw=1.2, label="roadmap vertices (server_status)")
ax2.set_ylabel("roadmap vertices")
for i, k in enumerate(kills):
    ax.axvline(float(k["t_s"]), color="tab:red", ls="--", lw=1.2,
               label=("SIGKILL" if k["why"] == "kill" else k["why"]) if i == 0 else None)
ax.set_xlabel("time since the first daemon was live [s]")
ax.set_ylabel("RSS [MiB]")
ax.set_ylim(bottom=0)
ax2.set_ylim(bottom=0)
ax.set_title("mrmp bench soak: mrmpd memory over time")
h1, l1 = ax.get_legend_handles_labels()
h2, l2 = ax2.get_legend_handles_labels()
ax.legend(h1 + h2, l1 + l2, loc="lower right", fontsize=8)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(out, dpi=120)
print(out)
)PY";
}

int Soak::report() {
  // Robot batches: each auto-mode team validated with the members whose plans
  // arrived (a subset of a conflict-free team plan is conflict-free).
  std::map<std::pair<std::string, std::string>, std::pair<int, std::string>> batch_result;
  int batches_ok = 0, batches_bad = 0, batch_robots = 0;
  for (auto& [key, b] : batches_) {
    const SoakWorkspace* w = nullptr;
    for (const SoakWorkspace& c : ws_)
      if (c.sc.workspace.name == b.workspace) w = &c;
    Scenario vsc = w->sc;
    vsc.agents.clear();
    std::vector<msg::RobotPlan> plans;
    for (const auto& [robot, plan] : b.plans) {
      vsc.agents.push_back(b.agents.at(robot));
      plans.push_back(plan);
    }
    Record tmp;
    validate_team(vsc, plans, &tmp);
    batch_result[key] = {tmp.valid, tmp.note};
    batch_robots += static_cast<int>(plans.size());
    (tmp.valid == 1 ? batches_ok : batches_bad)++;
  }
  for (Record& r : records_) {
    if (r.valid != -2) continue;
    auto it = batch_result.find({r.server, r.request_id});
    r.valid = it == batch_result.end() ? 0 : it->second.first;
    if (r.valid != 1) {
      r.ok = false;
      r.note += "; " + (it == batch_result.end() ? std::string("batch lost") : it->second.second);
    }
  }
  std::sort(records_.begin(), records_.end(),
            [](const Record& x, const Record& y) { return x.index < y.index; });

  int good = 0, bad = 0, team_n = 0, robot_n = 0, answered = 0, solved = 0, timeouts = 0;
  int resubmits = 0, robot_republished = 0, silent = 0, busy = 0, in_kill = 0;
  int team_valid = 0, team_invalid = 0, bad_ok = 0, good_bad_outcome = 0;
  std::map<std::string, int> codes;
  std::vector<double> lat_all, lat_good, lat_robot;
  std::vector<const Record*> failures;
  for (const Record& r : records_) {
    (r.kind == "good" || r.robot ? good : bad)++;
    (r.robot ? robot_n : team_n)++;
    if (r.answered) {
      ++answered;
      lat_all.push_back(r.latency_ms);
      if (r.robot) lat_robot.push_back(r.latency_ms);
      if (r.kind == "good") lat_good.push_back(r.latency_ms);
    }
    if (r.state == "solved") ++solved;
    if (r.status == "timeout") ++timeouts;
    codes[!r.answered           ? "(no answer)"
          : r.state == "solved" ? "solved"
          : !r.code.empty()     ? r.code
                                : r.status]++;
    if (r.robot)
      robot_republished += r.resubmits;
    else
      resubmits += r.resubmits;
    silent += r.silent_resends;
    busy += r.busy_retries;
    if (r.resubmits > 0 || r.run_final != r.run_submit) ++in_kill;
    if (!r.robot && r.state == "solved") (r.valid == 1 ? team_valid : team_invalid)++;
    if (r.kind != "good" && !r.robot && r.ok) ++bad_ok;
    if ((r.kind == "good" || r.robot) && r.answered && !r.ok) ++good_bad_outcome;
    if (!r.ok) failures.push_back(&r);
  }
  const int unanswered = static_cast<int>(tickets_.size()) - answered;

  std::printf("\n%-44s %s\n", "metric", "value");
  auto row = [](const std::string& k, const std::string& v) {
    std::printf("%-44s %s\n", k.c_str(), v.c_str());
  };
  auto num = [](double v, int prec = 0) {
    char b[64];
    std::snprintf(b, sizeof(b), "%.*f", prec, v);
    return std::string(b);
  };
  row("requests (team requests + robot goals)", std::to_string(records_.size()) + " (" +
                                                    std::to_string(team_n) + " + " +
                                                    std::to_string(robot_n) + ")");
  row("good / bad", std::to_string(good) + " / " + std::to_string(bad));
  row("answered with a final status", std::to_string(answered));
  row("solved", std::to_string(solved));
  row("timeout (good requests)", std::to_string(timeouts));
  std::string code_list;
  for (const auto& [c, n] : codes)
    code_list += (code_list.empty() ? "" : ", ") + c + " " + std::to_string(n);
  row("final codes", code_list);
  row("re-submitted after a kill (same id)", std::to_string(resubmits));
  row("robot goals published again after a kill", std::to_string(robot_republished));
  row("requests spanning a kill", std::to_string(in_kill));
  row("re-sent after 15 s without any status", std::to_string(silent));
  row("busy, retried under a new id", std::to_string(busy));
  row("latency all, median / p95 / max [ms]",
      num(quantile(lat_all, 0.5), 1) + " / " + num(quantile(lat_all, 0.95), 1) + " / " +
          num(lat_all.empty() ? 0 : *std::max_element(lat_all.begin(), lat_all.end()), 1));
  row("latency good team, median / p95 [ms]",
      num(quantile(lat_good, 0.5), 1) + " / " + num(quantile(lat_good, 0.95), 1));
  row("latency robot goals, median / p95 [ms]",
      num(quantile(lat_robot, 0.5), 1) + " / " + num(quantile(lat_robot, 0.95), 1));
  row("team plans validated (passed / failed)",
      std::to_string(team_valid) + " / " + std::to_string(team_invalid));
  row("robot batches validated (passed / failed)",
      std::to_string(batches_ok) + " / " + std::to_string(batches_bad) + " (" +
          std::to_string(batch_robots) + " robot plans)");
  row("bad requests with their code", std::to_string(bad_ok) + " / " + std::to_string(bad));
  row("kills (SIGKILL) performed", std::to_string(kills_done_) + " of " + std::to_string(a_.kills));
  row("duration [s]", num(final_elapsed_, 1));

  std::printf("\n%4s %-11s %8s %9s %9s %9s %9s %9s %8s  %s\n", "run", "server_id", "pid",
              "start[s]", "end[s]", "RSSmin", "RSSmax", "vertices", "served", "ended");
  long rss_max_all = 0;
  for (const DaemonRun& r : runs_) {
    auto mib = [](long kib) {
      char b[32];
      if (kib < 0) return std::string("-");
      std::snprintf(b, sizeof(b), "%.1fM", kib / 1024.0);
      return std::string(b);
    };
    std::printf("%4d %-11s %8d %9.1f %9.1f %9s %9s %9ld %8llu  %s\n", r.run, r.server_id.c_str(),
                static_cast<int>(r.first_pid), r.started_s, r.ended_s, mib(r.rss_min_kib).c_str(),
                mib(r.rss_max_kib).c_str(), r.vertices_last,
                static_cast<unsigned long long>(r.served_last), r.ended.c_str());
    rss_max_all = std::max(rss_max_all, r.rss_max_kib);
  }
  // The drift: over the second half of the longest run, how RSS moved against
  // the roadmaps (which the daemon keeps by design) and the requests served.
  {
    const DaemonRun* longest = nullptr;
    for (const DaemonRun& r : runs_)
      if (!longest || r.ended_s - r.live_s > longest->ended_s - longest->live_s) longest = &r;
    std::vector<const RssSample*> half;
    if (longest) {
      const double mid = 0.5 * (longest->live_s + longest->ended_s);
      for (const RssSample& x : rss_)
        if (x.run == longest->run && x.t_s >= mid) half.push_back(&x);
    }
    if (half.size() >= 2) {
      const RssSample& a0 = *half.front();
      const RssSample& a1 = *half.back();
      rss_drift_mib_ = (a1.kib - a0.kib) / 1024.0;
      std::printf(
          "\nsecond half of the longest run (run %d, %.0f s to %.0f s): RSS %+.1f MiB (%.1f -> "
          "%.1f), "
          "roadmap vertices %+ld, requests served %+lld\n",
          longest->run, a0.t_s, a1.t_s, rss_drift_mib_, a0.kib / 1024.0, a1.kib / 1024.0,
          a1.vertices - a0.vertices,
          static_cast<long long>(a1.served) - static_cast<long long>(a0.served));
    }
  }
  std::printf(
      "\nRSS over time (MiB, every %.0f s sample shown up to 40 rows; full series in %s):\n",
      a_.rss_period, a_.rss_csv.c_str());
  {
    const size_t n = rss_.size();
    const size_t step = std::max<size_t>(1, n / 40);
    for (size_t i = 0; i < n; i += step) {
      const RssSample& s = rss_[i];
      std::printf(
          "  t=%7.1f s  run %d  %7.1f MiB  %7ld vertices  %6llu served  (soak process %.1f MiB)\n",
          s.t_s, s.run, s.kib / 1024.0, s.vertices, static_cast<unsigned long long>(s.served),
          s.soak_kib / 1024.0);
    }
  }
  std::printf("\n%4s %-14s %8s %9s %10s %10s %10s %10s %9s  %s\n", "kill", "why", "t[s]",
              "inflight", "snapshot_v", "before_v", "after_v", "lost_v", "restart", "roadmaps");
  bool roadmaps_ok = true;
  for (const KillRecord& k : kills_) {
    std::printf("%4d %-14s %8.1f %9d %10ld %10ld %10ld %10ld %8.1fs  %s%s\n", k.number,
                k.why.c_str(), k.t_s, k.in_flight, k.snapshot_vertices, k.reported_before,
                k.reported_after, std::max(0L, k.reported_before - k.snapshot_vertices),
                k.restart_s, k.ok ? "ok" : "LOST ", k.ok ? "" : k.detail.c_str());
    roadmaps_ok = roadmaps_ok && k.ok;
  }

  const DaemonRun& last = runs_.back();
  const bool clean_exit = last.ended == "SIGTERM: exit 0";
  struct Check {
    std::string what;
    bool ok;
    std::string detail;
  };
  const std::vector<Check> checks = {
      {"every request answered with a final status", unanswered == 0,
       std::to_string(unanswered) + " unanswered"},
      {"every solved plan passes the validator", team_invalid == 0 && batches_bad == 0,
       std::to_string(team_invalid) + " team plans and " + std::to_string(batches_bad) +
           " robot batches failed"},
      {"bad requests got their error code", bad_ok == bad,
       std::to_string(bad - bad_ok) + " with another outcome"},
      {"good requests solved (or timed out)", good_bad_outcome == 0,
       std::to_string(good_bad_outcome) + " other outcomes"},
      {"daemon RSS bounded", rss_max_all > 0 && rss_max_all <= a_.rss_limit_mib * 1024,
       "max " + num(rss_max_all / 1024.0, 1) + " MiB, limit " + num(a_.rss_limit_mib) + " MiB"},
      {"no roadmap lost beyond the last snapshot", roadmaps_ok,
       std::to_string(kills_.size()) + " restarts checked"},
      {"SIGKILLs performed as asked", kills_done_ == a_.kills,
       std::to_string(kills_done_) + " of " + std::to_string(a_.kills)},
      {"daemon never died on its own; SIGTERM exits 0", !crashed_ && clean_exit, last.ended},
  };
  std::printf("\nchecks:\n");
  bool all = true;
  for (const Check& c : checks) {
    std::printf("  [%s] %s (%s)\n", c.ok ? "PASS" : "FAIL", c.what.c_str(), c.detail.c_str());
    all = all && c.ok;
  }
  if (silent > 0)
    std::printf("  [WARN] %d requests got no status at all within 15 s and were sent again\n",
                silent);
  if (!failures.empty()) {
    std::printf("\nfailed requests (first 20 of %zu):\n", failures.size());
    for (size_t i = 0; i < failures.size() && i < 20; ++i) {
      const Record& r = *failures[i];
      std::printf("  #%d p%d %s %s %s: expected %s, got %s/%s %s; %s %s\n", r.index, r.participant,
                  r.robot ? "robot" : "team", r.workspace.c_str(), r.request_id.c_str(),
                  r.expected.c_str(), r.state.c_str(),
                  r.code.empty() ? r.status.c_str() : r.code.c_str(), r.message.c_str(),
                  r.kind.c_str(), r.note.c_str());
    }
  }

  // Files.
  {
    std::ofstream f(a_.csv);
    f << "index,participant,client,workspace,request_id,kind,expected,state,status,code,ok,"
         "resubmits,silent_resends,busy_retries,t_submit_s,latency_ms,agents,cost,valid,"
         "reused_plan,run_submit,run_final,message,note\n";
    for (const Record& r : records_) {
      f << r.index << "," << r.participant << "," << (r.robot ? "robot" : "team") << ","
        << csv_field(r.workspace) << "," << csv_field(r.request_id) << "," << r.kind << ","
        << r.expected << "," << r.state << "," << r.status << "," << r.code << "," << (r.ok ? 1 : 0)
        << "," << r.resubmits << "," << r.silent_resends << "," << r.busy_retries << ","
        << r.t_submit_s << "," << r.latency_ms << "," << r.agents << "," << r.cost << "," << r.valid
        << "," << (r.reused ? 1 : 0) << "," << r.run_submit << "," << r.run_final << ","
        << csv_field(r.message) << "," << csv_field(r.note) << "\n";
    }
  }
  {
    std::ofstream f(a_.rss_csv);
    f << "t_s,run,pid,rss_kib,rss_mib,roadmap_vertices,requests_served,soak_rss_kib\n";
    for (const RssSample& s : rss_)
      f << s.t_s << "," << s.run << "," << s.pid << "," << s.kib << "," << s.kib / 1024.0 << ","
        << s.vertices << "," << s.served << "," << s.soak_kib << "\n";
  }
  const fs::path kills_csv = out_ / "kills.csv";
  {
    std::ofstream f(kills_csv);
    f << "kill,why,t_s,in_flight,snapshot_roadmaps,snapshot_vertices,reported_before,"
         "reported_after,restart_s,ok,detail\n";
    for (const KillRecord& k : kills_)
      f << k.number << "," << k.why << "," << k.t_s << "," << k.in_flight << ","
        << k.snapshot_roadmaps << "," << k.snapshot_vertices << "," << k.reported_before << ","
        << k.reported_after << "," << k.restart_s << "," << (k.ok ? 1 : 0) << ","
        << csv_field(k.detail) << "\n";
  }
  std::printf("\nfiles: %s (per request), %s (RSS over time), %s, daemon logs %s/mrmpd-*.log\n",
              a_.csv.c_str(), a_.rss_csv.c_str(), kills_csv.c_str(), out_.c_str());
  if (a_.plots) {
    const fs::path script = out_ / "plot_rss.py";
    write_plot_script(script);
    const std::string png = (out_ / "rss.png").string();
    const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + a_.rss_csv + "' '" +
                            kills_csv.string() + "' '" + png + "' > /dev/null";
    if (std::system(cmd.c_str()) != 0) {
      std::cerr << "mrmp bench soak: plotting failed (" << cmd << ")\n";
      all = false;
    } else {
      std::printf("plot: %s\n", png.c_str());
    }
  }
  std::printf("soak: %s\n", all ? "PASS" : "FAIL");
  return all ? kExitOk : kExitNotSolved;
}

}  // namespace

void add_bench_soak(CLI::App& bench, int* exit_code) {
  auto a = std::make_shared<SoakArgs>();
  auto* cmd = bench.add_subcommand(
      "soak",
      "A long run of a real mrmpd: many participants, bad requests, SIGKILLs and restarts; "
      "checks answers, plans, codes, memory and roadmaps");
  cmd->add_option("--mrmpd", a->mrmpd,
                  "the daemon (default: ../server/mrmpd next to mrmp, or PATH)");
  cmd->add_option("--examples", a->examples, "folder of the workspaces (default: <repo>/examples)");
  cmd->add_option("--workspaces", a->workspaces, "workspace files in --examples")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "output folder; its state/ is the daemon's --state-dir")
      ->capture_default_str();
  cmd->add_option("--requests", a->requests, "requests (team requests and robot goals)")
      ->capture_default_str();
  cmd->add_option("--participants", a->participants,
                  "client participants, one thread and one DDS participant each")
      ->capture_default_str();
  cmd->add_option("--robots", a->robots,
                  "of the participants, RobotClients (default: a quarter; the rest TeamClients)");
  cmd->add_option("--duration", a->duration, "seconds over which the requests are spread")
      ->capture_default_str();
  cmd->add_option("--bad-fraction", a->bad_fraction, "fraction of bad requests (0 to 0.5)")
      ->capture_default_str();
  cmd->add_option("--kills", a->kills, "SIGKILLs of the daemon at random moments")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the request mix and the kill moments")
      ->capture_default_str();
  cmd->add_option("--time-limit", a->time_limit, "time limit of each good team request [s]")
      ->capture_default_str();
  cmd->add_option("--workers", a->workers, "mrmpd --workers")->capture_default_str();
  cmd->add_option("--queue", a->queue, "mrmpd --queue (default: participants + 8)");
  cmd->add_option("--rss-period", a->rss_period, "seconds between RSS samples")
      ->capture_default_str();
  cmd->add_option("--rss-limit", a->rss_limit_mib, "MiB the daemon's RSS must stay under")
      ->capture_default_str();
  cmd->add_option("--request-timeout", a->request_timeout,
                  "seconds without a final status after which a request counts as unanswered")
      ->capture_default_str();
  cmd->add_option("--restart-timeout", a->restart_timeout,
                  "seconds a (re)started daemon has to become live")
      ->capture_default_str();
  cmd->add_option("--csv", a->csv, "per-request CSV (default: OUT/requests.csv)");
  cmd->add_option("--rss-csv", a->rss_csv, "RSS-over-time CSV (default: OUT/rss.csv)");
  cmd->add_flag("--plots", a->plots, "draw OUT/rss.png with /usr/bin/python3 (matplotlib)");
  cmd->callback([a, exit_code] { *exit_code = Soak(*a).run(); });
}

}  // namespace mrmp::cli
