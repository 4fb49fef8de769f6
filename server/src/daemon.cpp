#include "daemon.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <variant>

#include "mrmp/client/topics.h"
#include "mrmp/core/identifier.h"
#include "mrmp/core/planner.h"
#include "mrmp/io/scenario_loader.h"
#include "mrmp/io/workspace_bundle.h"
#include "mrmp/store/roadmap_persistence.h"
#include "request_mapping.h"
#include "state_dir.h"
#include "wire_checks.h"

namespace mrmp::server {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

namespace {

constexpr const char* kVersion = "0.1.0";

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string hex(uint64_t v) {
  std::ostringstream s;
  s << std::hex << v;
  return s.str();
}

std::string default_server_id() {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  return std::string("mrmpd-") + host + "-" + std::to_string(getpid());
}

// A workspace and the roadmaps kept for it across requests.
struct WorkspaceState {
  WorkspaceState(Scenario s, uint64_t rev, std::vector<std::string> model_names)
      : base(std::move(s)),
        revision(rev),
        models(std::move(model_names)),
        roadmaps(base.workspace) {}
  Scenario base;  // workspace, robot models, planner defaults
  uint64_t revision;
  std::vector<std::string> models;
  std::mutex planning;  // one request at a time plans on `roadmaps`
  RoadmapSet roadmaps;
  std::mutex info_mutex;
  std::vector<msg::RoadmapInfo> roadmap_info;  // updated after each request
};

struct Job {
  std::string request_id, client_id, workspace_name;
  std::string requester;  // the participant that sent the request (GUID), empty for auto mode
  std::map<std::string, uint32_t> goal_sequences;  // robot -> the goal this request answers
  std::shared_ptr<WorkspaceState> workspace;
  Scenario scenario;
  std::vector<std::string> robots;
  std::atomic<bool> cancel{false};
  Progress progress;
  Clock::time_point received = Clock::now();
  bool from_robot_goals = false;  // some agent's goal came from mrmp/robot_goal
  std::mutex status_mutex;        // orders progress updates before the final status
  bool finished = false;
  bool started = false;
};

using RequestError = WireError;

// The GUID of the participant whose writer wrote a sample, as hex; empty
// when the writer is no longer known.
std::string writer_participant(dds_entity_t reader, dds_instance_handle_t publication) {
  return dds::participant_of_publication(reader, publication);
}

DaemonConfig resolved(DaemonConfig c) {
  if (c.server_id.empty()) c.server_id = default_server_id();
  if (c.state_dir.empty()) c.state_dir = default_state_dir();
  return c;
}

std::vector<msg::RoadmapInfo> roadmap_info_of(const RoadmapSet& set) {
  std::vector<msg::RoadmapInfo> info;
  for (const auto& [key, prm] : set.roadmaps()) {
    info.push_back(msg::RoadmapInfo{key, prm->roadmap().num_vertices(), prm->roadmap().num_edges(),
                                    prm->roadmap().num_components()});
  }
  return info;
}

}  // namespace

struct Daemon::Impl {
  explicit Impl(DaemonConfig c);
  ~Impl() { stop_intake(); }  // if run() never got to shutdown()
  void stop_intake();

  DaemonConfig config;
  StateDirLock state_lock;  // before anything else: a second daemon stops here
  uint64_t epoch;           // this run's, on config.state_dir
  Clock::time_point started = Clock::now();

  dds::Participant participant;
  dds::Topic<mrmp_msg_WorkspaceSpec> workspace_topic;
  dds::Topic<mrmp_msg_RobotGoal> goal_topic;
  dds::Topic<mrmp_msg_TeamRequest> request_topic;
  dds::Topic<mrmp_msg_RobotPlan> plan_topic;
  dds::Topic<mrmp_msg_RequestStatus> status_topic;
  dds::Topic<mrmp_msg_CancelRequest> cancel_topic;
  dds::Topic<mrmp_msg_ServerStatus> server_topic;
  dds::Topic<mrmp_msg_Ping> ping_topic;
  dds::Topic<dds::PongTag> pong_topic;
  dds::Reader<mrmp_msg_WorkspaceSpec> workspace_reader;
  dds::Reader<mrmp_msg_RobotGoal> goal_reader;
  dds::Reader<mrmp_msg_TeamRequest> request_reader;
  dds::Reader<mrmp_msg_CancelRequest> cancel_reader;
  dds::Reader<mrmp_msg_Ping> ping_reader;
  dds::Writer<mrmp_msg_RobotPlan> plan_writer;
  dds::Writer<mrmp_msg_RequestStatus> status_writer;
  dds::Writer<mrmp_msg_ServerStatus> server_writer;
  dds::Entity pong_writer;

  // Workspaces (I/O thread writes, workers read their own shared_ptr).
  std::mutex workspaces_mutex;
  std::map<std::string, std::shared_ptr<WorkspaceState>> workspaces;

  // Robot goals by (workspace, robot), with when they came; I/O thread only.
  std::map<std::pair<std::string, std::string>, msg::RobotGoal> goals;
  std::map<std::pair<std::string, std::string>, Clock::time_point> goal_times;
  struct Batch {
    Clock::time_point due;
    std::set<std::string> robots;
  };
  std::map<std::string, Batch> batches;  // auto mode, by workspace
  long auto_requests = 0;

  // The queue and the running jobs.
  std::mutex queue_mutex;
  std::condition_variable queue_cv;
  std::deque<std::shared_ptr<Job>> queue;
  std::map<std::string, std::shared_ptr<Job>> jobs;  // queued or running, by request id
  bool closing = false;
  std::atomic<int> busy_workers{0};
  std::atomic<uint64_t> served{0};

  std::atomic<uint64_t> plans_published{0};  // this run's; the low half of plan_revision

  // Workspace samples waiting to be parsed, off the I/O thread (assimp and
  // urdfdom run on the intake thread). At most kIntakeQueue; a newer sample
  // of a waiting workspace replaces it.
  static constexpr size_t kIntakeQueue = 4;
  std::mutex intake_mutex;
  std::condition_variable intake_cv;
  std::deque<msg::WorkspaceSpec> intake_queue;
  bool intake_closing = false;
  std::thread intake_thread;

  // Final statuses, unregistered after status_retention_s.
  std::deque<std::pair<Clock::time_point, std::string>> finished_statuses;
  std::mutex finished_mutex;

  std::vector<std::thread> workers;
  std::unique_ptr<store::RoadmapPersistence> persistence;  // state_dir/roadmaps

  // Workspaces.
  // False (and a resource_limit status) when it would pass max_workspaces.
  bool add_workspace(Scenario sc, uint64_t revision, const std::string& origin);
  void load_workspace_file(const std::string& path);
  void reload_saved_workspaces();
  void workspace_failed(const std::string& name, uint64_t revision, const std::string& code,
                        const std::string& message);
  void on_workspace_sample(const mrmp_msg_WorkspaceSpec& m);          // I/O thread
  void on_workspace(const msg::WorkspaceSpec& spec, bool from_disk);  // intake thread
  void intake();

  // Requests.
  void on_goal(const msg::RobotGoal& g);
  void expire_goals();
  void on_request(const msg::TeamRequest& r, const std::string& requester);
  void on_cancel(const std::string& request_id, const std::string& client_id,
                 const std::string& sender);
  void flush_batches(bool all);
  std::variant<std::shared_ptr<Job>, RequestError> resolve(const msg::TeamRequest& r);
  void enqueue(std::shared_ptr<Job> job);
  void reject(const msg::TeamRequest& r, mrmp_msg_PlanStatus status, const RequestError& e);

  // Workers.
  void work();
  void run_job(Job& job);
  void publish_plans(Job& job, const Plan& plan);
  void publish_final(Job& job, const Plan& plan);
  void publish_progress();
  void publish_status(const msg::RequestStatus& s);
  void publish_server_status();
  void expire_statuses();
  void shutdown();
};

Daemon::Impl::Impl(DaemonConfig c)
    : config(resolved(std::move(c))),
      state_lock(config.state_dir, config.server_id),
      epoch(next_epoch(config.state_dir)),
      participant(),
      workspace_topic(participant, dds::workspace_qos()),
      goal_topic(participant, dds::robot_goal_qos()),
      request_topic(participant, dds::team_request_qos()),
      plan_topic(participant, dds::plan_qos()),
      status_topic(participant, dds::request_status_qos()),
      cancel_topic(participant, dds::cancel_qos()),
      server_topic(participant, dds::server_status_qos(milliseconds(
                                    static_cast<long>(config.liveliness_lease_s * 1000)))),
      ping_topic(participant, dds::ping_qos()),
      pong_topic(participant, dds::ping_qos()),
      // Every reader's sample cache is bounded, whatever the writers send.
      // Instances are not: each request id stays an instance while its
      // writer lives, and at a max_instances limit Cyclone 0.10 blocks its
      // receive thread, so the daemon stopped hearing anyone after 1024
      // request ids (found by mrmp bench soak).
      workspace_reader(participant, workspace_topic,
                       dds::Qos(dds::workspace_qos()).resource_limits(4, DDS_LENGTH_UNLIMITED, 1)),
      goal_reader(participant, goal_topic,
                  dds::Qos(dds::robot_goal_qos()).resource_limits(4096, DDS_LENGTH_UNLIMITED, 1)),
      request_reader(
          participant, request_topic,
          dds::Qos(dds::team_request_qos()).resource_limits(1024, DDS_LENGTH_UNLIMITED, 16)),
      cancel_reader(participant, cancel_topic,
                    dds::Qos(dds::cancel_qos()).resource_limits(1024, DDS_LENGTH_UNLIMITED, 1)),
      ping_reader(participant, ping_topic,
                  dds::Qos(dds::ping_qos()).resource_limits(256, DDS_LENGTH_UNLIMITED, 1)),
      plan_writer(participant, plan_topic, dds::plan_qos()),
      status_writer(participant, status_topic, dds::request_status_qos()),
      server_writer(participant, server_topic,
                    dds::server_status_qos(
                        milliseconds(static_cast<long>(config.liveliness_lease_s * 1000)))),
      pong_writer(dds::check(
          dds_create_writer(participant.get(), pong_topic.get(), dds::ping_qos().get(), nullptr),
          "create pong writer")) {
  spdlog::info("mrmpd {}: state dir {}, epoch {}", config.server_id, config.state_dir, epoch);
  persistence =
      std::make_unique<store::RoadmapPersistence>(fs::path(config.state_dir) / "roadmaps");
  for (const std::string& f : config.workspace_files) load_workspace_file(f);
  reload_saved_workspaces();
  intake_thread = std::thread([this] { intake(); });
}

void Daemon::Impl::reload_saved_workspaces() {
  std::vector<std::string> errors;
  for (const msg::WorkspaceSpec& spec : saved_workspaces(config.state_dir, &errors)) {
    {
      std::lock_guard<std::mutex> lock(workspaces_mutex);
      if (workspaces.count(spec.workspace)) {
        spdlog::info("saved workspace '{}' not reloaded: a workspace file of the config has it",
                     spec.workspace);
        continue;
      }
    }
    on_workspace(spec, true);
  }
  for (const std::string& e : errors) spdlog::error("{}", e);
}

bool Daemon::Impl::add_workspace(Scenario sc, uint64_t revision, const std::string& origin) {
  {
    std::lock_guard<std::mutex> lock(workspaces_mutex);
    if (!workspaces.count(sc.workspace.name) &&
        static_cast<int>(workspaces.size()) >= config.max_workspaces) {
      return false;
    }
  }
  std::vector<std::string> models;
  for (const auto& [name, m] : sc.robot_models) models.push_back(name);
  const std::string name = sc.workspace.name;
  auto state = std::make_shared<WorkspaceState>(std::move(sc), revision, models);
  persistence->attach(&state->roadmaps);
  const int loaded = persistence->preload(state->base, &state->roadmaps);
  state->roadmap_info = roadmap_info_of(state->roadmaps);
  if (loaded > 0) {
    spdlog::info("workspace '{}': {} stored roadmaps loaded, {} vertices", name, loaded,
                 state->roadmaps.total_vertices());
  }
  {
    std::lock_guard<std::mutex> lock(workspaces_mutex);
    auto it = workspaces.find(name);
    if (it != workspaces.end()) {
      spdlog::info("workspace '{}': revision {} replaces {} ({}); stored roadmaps are revalidated",
                   name, hex(revision), hex(it->second->revision), origin);
    } else {
      spdlog::info("workspace '{}': revision {} added ({}), {} robot models", name, hex(revision),
                   origin, models.size());
    }
    workspaces[name] = state;
  }
  return true;
}

void Daemon::Impl::load_workspace_file(const std::string& path) {
  Scenario sc = server::load_workspace_file(path, config.intake);
  io::WorkspaceBundle b = io::read_bundle(path, false);  // its files were confined above
  if (!add_workspace(std::move(sc), b.revision, path)) {
    throw std::runtime_error(path + ": more workspaces than max_workspaces (" +
                             std::to_string(config.max_workspaces) + ")");
  }
}

void Daemon::Impl::workspace_failed(const std::string& name, uint64_t revision,
                                    const std::string& code, const std::string& message) {
  spdlog::error("workspace '{}' revision {} rejected: {}: {}", name, hex(revision), code, message);
  msg::RequestStatus s;
  s.request_id = "workspace:" + name;
  if (s.request_id.size() > kMaxIdentifierLength) s.request_id.resize(kMaxIdentifierLength);
  s.server_id = config.server_id;
  s.workspace = name.size() > kMaxIdentifierLength ? "" : name;
  s.state = mrmp_msg_STATE_FAILED;
  s.status = code == "resource_limit" ? mrmp_msg_STATUS_BUSY : mrmp_msg_STATUS_INVALID_REQUEST;
  s.error_code = code;
  s.message = message;
  publish_status(s);
}

void Daemon::Impl::on_workspace_sample(const mrmp_msg_WorkspaceSpec& m) {
  // Checked on the sample as it arrived, before a byte of it is copied.
  const std::string name = m.workspace;
  if (auto p = identifier_problem("workspace", name)) {
    return workspace_failed(name, m.revision, "invalid_identifier", *p);
  }
  const size_t bytes = sample_bytes(m);
  if (bytes > config.intake.max_workspace_bytes) {
    return workspace_failed(name, m.revision, "workspace_too_large",
                            "the workspace sample carries " + std::to_string(bytes) +
                                " bytes, over the daemon's limit of " +
                                std::to_string(config.intake.max_workspace_bytes));
  }
  {
    std::lock_guard<std::mutex> lock(workspaces_mutex);
    auto it = workspaces.find(name);
    if (it != workspaces.end() && it->second->revision == m.revision) return;  // have it
  }
  msg::WorkspaceSpec spec = msg::from_msg(m);
  {
    std::lock_guard<std::mutex> lock(intake_mutex);
    auto same = std::find_if(intake_queue.begin(), intake_queue.end(),
                             [&](const msg::WorkspaceSpec& w) { return w.workspace == name; });
    if (same != intake_queue.end()) {
      *same = std::move(spec);
    } else if (intake_queue.size() >= kIntakeQueue) {
      return workspace_failed(name, m.revision, "busy",
                              "workspaces are arriving faster than they can be parsed; "
                              "publish it again later");
    } else {
      intake_queue.push_back(std::move(spec));
    }
  }
  intake_cv.notify_one();
}

void Daemon::Impl::intake() {
  for (;;) {
    msg::WorkspaceSpec spec;
    {
      std::unique_lock<std::mutex> lock(intake_mutex);
      intake_cv.wait(lock, [&] { return intake_closing || !intake_queue.empty(); });
      if (intake_closing) return;
      spec = std::move(intake_queue.front());
      intake_queue.pop_front();
    }
    on_workspace(spec, false);
  }
}

void Daemon::Impl::on_workspace(const msg::WorkspaceSpec& spec, bool from_disk) {
  try {
    auto parsed = parse_workspace_sample(spec, config.intake);
    if (auto* e = std::get_if<IntakeError>(&parsed)) {
      return workspace_failed(spec.workspace, spec.revision, e->code, e->message);
    }
    // Saved before it is served: a restarted daemon serves it again.
    if (!from_disk) save_workspace(config.state_dir, spec);
    if (!add_workspace(std::move(std::get<Scenario>(parsed)), spec.revision,
                       from_disk ? "saved in the state dir" : "mrmp/workspace")) {
      return workspace_failed(spec.workspace, spec.revision, "resource_limit",
                              "the daemon serves " + std::to_string(config.max_workspaces) +
                                  " workspaces already (max_workspaces)");
    }
    publish_server_status();
  } catch (const std::bad_alloc&) {
    workspace_failed(spec.workspace, spec.revision, "out_of_memory",
                     "out of memory while parsing the workspace");
  } catch (const std::exception& e) {
    workspace_failed(spec.workspace, spec.revision, "internal_error", e.what());
  } catch (...) {
    workspace_failed(spec.workspace, spec.revision, "internal_error", "unknown exception");
  }
}

void Daemon::Impl::on_goal(const msg::RobotGoal& g) {
  if (auto e = check_goal(g)) {
    spdlog::warn("robot goal {}/{} dropped: {}: {}", g.workspace.substr(0, 64),
                 g.robot.substr(0, 64), e->code, e->message);
    return;
  }
  auto key = std::make_pair(g.workspace, g.robot);
  auto it = goals.find(key);
  if (it == goals.end() && static_cast<int>(goals.size()) >= config.max_goals) {
    spdlog::error("robot goal {}/{} dropped: resource_limit: {} robot goals are held (max_goals)",
                  g.workspace, g.robot, goals.size());
    return;
  }
  goal_times[key] = Clock::now();
  if (it != goals.end() && it->second.sequence_number == g.sequence_number &&
      it->second.goal.size() == g.goal.size() && it->second.goal == g.goal) {
    return;  // the same goal again (a re-delivered transient-local sample)
  }
  goals[key] = g;
  spdlog::debug("robot goal: {}/{} team '{}' seq {}", g.workspace, g.robot, g.team_id,
                g.sequence_number);
  if (g.team_id.empty()) {
    Batch& b = batches[g.workspace];
    if (b.robots.empty()) {
      b.due = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(config.batch_window_s));
    }
    b.robots.insert(g.robot);
  }
}

void Daemon::Impl::expire_goals() {
  const auto now = Clock::now();
  for (auto it = goal_times.begin(); it != goal_times.end();) {
    if (seconds_between(it->second, now) > config.goal_ttl_s) {
      spdlog::info("robot goal {}/{} expired after {:.0f} s", it->first.first, it->first.second,
                   config.goal_ttl_s);
      goals.erase(it->first);
      it = goal_times.erase(it);
    } else {
      ++it;
    }
  }
}

void Daemon::Impl::flush_batches(bool all) {
  const auto now = Clock::now();
  for (auto it = batches.begin(); it != batches.end();) {
    if (!all && it->second.due > now) {
      ++it;
      continue;
    }
    msg::TeamRequest r;
    r.request_id = "auto-" + std::to_string(++auto_requests) + "-" + it->first;
    if (r.request_id.size() > kMaxIdentifierLength) r.request_id.resize(kMaxIdentifierLength);
    r.client_id = config.server_id;
    r.workspace = it->first;
    {
      // Auto requests plan with the workspace's planner defaults.
      std::lock_guard<std::mutex> lock(workspaces_mutex);
      auto ws = workspaces.find(it->first);
      if (ws != workspaces.end()) {
        r.options.time_limit = ws->second->base.planner.time_limit;
        r.options.seed = ws->second->base.planner.seed;
        r.options.allow_wait = ws->second->base.planner.allow_wait;
      }
    }
    for (const std::string& robot : it->second.robots) {
      msg::AgentSpec a;
      a.id = robot;
      a.use_robot_goal = true;
      r.agents.push_back(a);
    }
    spdlog::info("auto mode: request {} plans {} robots of workspace '{}'", r.request_id,
                 r.agents.size(), r.workspace);
    it = batches.erase(it);
    on_request(r, "");
  }
}

std::variant<std::shared_ptr<Job>, RequestError> Daemon::Impl::resolve(const msg::TeamRequest& r) {
  std::shared_ptr<WorkspaceState> ws;
  {
    std::lock_guard<std::mutex> lock(workspaces_mutex);
    auto it = workspaces.find(r.workspace);
    if (it != workspaces.end()) ws = it->second;
  }
  if (!ws) return RequestError{"unknown_workspace", "unknown workspace '" + r.workspace + "'", ""};
  auto mapped = map_request(r, ws->base, goals);
  if (auto* e = std::get_if<WireError>(&mapped)) return *e;
  MappedRequest& m = std::get<MappedRequest>(mapped);
  auto job = std::make_shared<Job>();
  job->request_id = r.request_id;
  job->client_id = r.client_id;
  job->workspace_name = r.workspace;
  job->workspace = ws;
  job->scenario = std::move(m.scenario);
  job->robots = std::move(m.robots);
  job->from_robot_goals = m.from_robot_goals;
  job->goal_sequences = std::move(m.goal_sequences);
  return job;
}

void Daemon::Impl::reject(const msg::TeamRequest& r, mrmp_msg_PlanStatus status,
                          const RequestError& e) {
  spdlog::warn("request {} from '{}' rejected: {}: {}{}", r.request_id, r.client_id, e.code,
               e.message, e.agent.empty() ? "" : " (agent " + e.agent + ")");
  msg::RequestStatus s;
  s.request_id = r.request_id;
  s.client_id = r.client_id;
  s.server_id = config.server_id;
  s.workspace = r.workspace;
  s.state = mrmp_msg_STATE_FAILED;
  s.status = status;
  s.error_code = e.code;
  s.message = e.message;
  s.agent = e.agent;
  publish_status(s);
}

void Daemon::Impl::on_request(const msg::TeamRequest& r, const std::string& requester) {
  if (auto e = check_request_ids(r)) {
    // The status goes out under the request id as given (a bounded string on
    // the wire); nothing of the request is kept.
    return reject(r, mrmp_msg_STATUS_INVALID_REQUEST, *e);
  }
  spdlog::info("request {} from '{}': workspace '{}', {} agents{}", r.request_id, r.client_id,
               r.workspace, r.agents.size(), r.team_id.empty() ? "" : ", team " + r.team_id);
  if (r.request_id.empty()) {
    spdlog::warn("request without a request_id from '{}' ignored", r.client_id);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(queue_mutex);
    if (jobs.count(r.request_id)) {
      spdlog::warn("request {} is already queued or running; the duplicate is ignored",
                   r.request_id);
      return;
    }
  }
  auto resolved = resolve(r);
  if (auto* e = std::get_if<RequestError>(&resolved)) {
    return reject(r, mrmp_msg_STATUS_INVALID_REQUEST, *e);
  }
  auto job = std::get<std::shared_ptr<Job>>(resolved);
  job->requester = requester;
  enqueue(std::move(job));
}

void Daemon::Impl::enqueue(std::shared_ptr<Job> job) {
  {
    std::unique_lock<std::mutex> lock(queue_mutex);
    if (closing || static_cast<int>(queue.size()) >= config.queue_capacity) {
      lock.unlock();
      msg::TeamRequest r;
      r.request_id = job->request_id;
      r.client_id = job->client_id;
      r.workspace = job->workspace_name;
      return reject(r, mrmp_msg_STATUS_BUSY,
                    RequestError{"busy",
                                 closing ? "the daemon is shutting down"
                                         : "the request queue is full (" +
                                               std::to_string(config.queue_capacity) + " waiting)",
                                 ""});
    }
    queue.push_back(job);
    jobs[job->request_id] = job;
  }
  msg::RequestStatus s;
  s.request_id = job->request_id;
  s.client_id = job->client_id;
  s.server_id = config.server_id;
  s.workspace = job->workspace_name;
  s.state = mrmp_msg_STATE_QUEUED;
  {
    std::lock_guard<std::mutex> lock(job->status_mutex);
    if (!job->started && !job->finished) publish_status(s);
  }
  queue_cv.notify_one();
}

void Daemon::Impl::on_cancel(const std::string& request_id, const std::string& client_id,
                             const std::string& sender) {
  if (auto e = check_cancel(request_id, client_id)) {
    spdlog::warn("cancel dropped: {}: {}", e->code, e->message);
    return;
  }
  std::shared_ptr<Job> job;
  bool was_queued = false;
  {
    std::lock_guard<std::mutex> lock(queue_mutex);
    auto it = jobs.find(request_id);
    if (it == jobs.end()) {
      spdlog::info("cancel of {}: not queued or running", request_id);
      return;
    }
    // Only the participant that sent a request may cancel it (under DDS
    // Security a participant's identity is authenticated).
    if (it->second->requester.empty() || sender.empty() || sender != it->second->requester) {
      spdlog::warn("cancel of {} from participant {} refused: the request came from {}", request_id,
                   sender.empty() ? "(unknown)" : sender,
                   it->second->requester.empty() ? "the daemon's auto mode"
                                                 : "participant " + it->second->requester);
      return;
    }
    job = it->second;
    auto q = std::find(queue.begin(), queue.end(), job);
    if (q != queue.end()) {
      queue.erase(q);
      jobs.erase(it);
      was_queued = true;
    }
  }
  job->cancel.store(true);
  spdlog::info("cancel of {} ({})", request_id, was_queued ? "was queued" : "running");
  if (was_queued) {
    Plan p = failed_plan(Status::kCancelled, PlanError{"cancelled", "cancelled while queued", ""});
    publish_final(*job, p);
  }
}

void Daemon::Impl::work() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(queue_mutex);
      queue_cv.wait(lock, [&] { return closing || !queue.empty(); });
      if (queue.empty()) return;
      job = queue.front();
      queue.pop_front();
    }
    busy_workers.fetch_add(1);
    run_job(*job);
    busy_workers.fetch_sub(1);
    {
      std::lock_guard<std::mutex> lock(queue_mutex);
      jobs.erase(job->request_id);
    }
    served.fetch_add(1);
  }
}

void Daemon::Impl::run_job(Job& job) {
  {
    std::lock_guard<std::mutex> lock(job.status_mutex);
    job.started = true;
  }
  Plan plan;
  std::vector<store::RoadmapPersistence::Pending> snapshots;
  try {
    std::lock_guard<std::mutex> planning(job.workspace->planning);
    PlanContext ctx;
    ctx.cancel = &job.cancel;
    ctx.roadmaps = &job.workspace->roadmaps;
    ctx.progress = &job.progress;
    ctx.limits = config.limits;
    ctx.reuse_plans = config.reuse_plans;
    if (job.cancel.load()) {
      plan = failed_plan(Status::kCancelled, PlanError{"cancelled", "cancelled", ""});
    } else {
      plan = plan_team(job.scenario, ctx);
    }
    // Copy what changed while planning is locked out; write after.
    snapshots = persistence->collect(job.workspace->roadmaps);
    std::vector<msg::RoadmapInfo> info = roadmap_info_of(job.workspace->roadmaps);
    std::lock_guard<std::mutex> lock(job.workspace->info_mutex);
    job.workspace->roadmap_info = std::move(info);
  } catch (const std::bad_alloc&) {
    spdlog::error("request {}: out of memory", job.request_id);
    plan = failed_plan(Status::kInternalError,
                       PlanError{"out_of_memory", "out of memory while planning", ""});
  } catch (const std::exception& e) {
    spdlog::error("request {}: internal error: {}", job.request_id, e.what());
    plan = failed_plan(Status::kInternalError, PlanError{"internal_error", e.what(), ""});
  } catch (...) {
    spdlog::error("request {}: internal error: unknown exception", job.request_id);
    plan =
        failed_plan(Status::kInternalError, PlanError{"internal_error", "unknown exception", ""});
  }
  if (plan.stats.planning_time_s == 0.0)
    plan.stats.planning_time_s = seconds_between(job.received, Clock::now());
  if (plan.status == Status::kSolved) {
    spdlog::info(
        "request {}: solved by {} in {:.3f} s, cost {:.3f} (bound {:.3f}), {} CT nodes, "
        "{} growths{}",
        job.request_id, to_string(plan.algorithm), plan.stats.planning_time_s, plan.cost,
        plan.lower_bound, plan.stats.conflict_tree_nodes, plan.stats.roadmap_growths,
        plan.stats.reused ? " (the plan memo's: a repeat on unchanged roadmaps)" : "");
  } else {
    spdlog::warn(
        "request {}: {}: {}{}", job.request_id, to_string(plan.status),
        plan.error ? plan.error->code + ": " + plan.error->message : "",
        plan.error && !plan.error->agent.empty() ? " (agent " + plan.error->agent + ")" : "");
  }
  publish_plans(job, plan);
  publish_final(job, plan);
  if (!snapshots.empty()) persistence->write(std::move(snapshots));
}

void Daemon::Impl::publish_plans(Job& job, const Plan& plan) {
  // An invalid request from a planner front end never reaches the robots'
  // plan topics, so their previous plans stay. Every other outcome, and any
  // outcome of a request built from the robots' own goals, tells each robot.
  if (plan.status == Status::kInvalidRequest && !job.from_robot_goals) return;
  for (const Agent& a : job.scenario.agents) {
    msg::RobotPlan rp;
    rp.workspace = job.workspace_name;
    rp.robot = a.id;
    rp.request_id = job.request_id;
    // The epoch in the high half: revisions rise across restarts on one state dir.
    rp.plan_revision = (epoch << 32) | (plans_published.fetch_add(1) + 1);
    rp.server_id = config.server_id;
    rp.epoch = epoch;
    auto seq = job.goal_sequences.find(a.id);
    rp.goal_sequence = seq == job.goal_sequences.end() ? 0 : seq->second;
    rp.status = msg::to_msg(plan.status);
    rp.algorithm = to_string(plan.algorithm);
    rp.objective = to_string(plan.objective);
    rp.time_step = plan.time_step;
    for (const AgentPath& p : plan.agents) {
      if (p.id == a.id) rp.waypoints = p.waypoints;
    }
    rp.team = job.robots;
    rp.team_cost = plan.cost;
    rp.lower_bound = plan.lower_bound;
    rp.planning_time_s = plan.stats.planning_time_s;
    rp.conflict_tree_nodes = plan.stats.conflict_tree_nodes;
    rp.roadmap_growths = plan.stats.roadmap_growths;
    rp.reused_plan = plan.stats.reused;
    auto v = plan.stats.roadmap_vertices.find(a.id);
    rp.roadmap_vertices = v == plan.stats.roadmap_vertices.end() ? 0 : v->second;
    try {
      auto m = msg::to_msg(rp);
      dds_return_t rc = plan_writer.try_write(m.get());
      if (rc < 0) spdlog::error("plan of {}: write failed: {}", a.id, dds_strretcode(rc));
    } catch (const std::length_error& e) {
      spdlog::error("plan of {} does not fit the wire type: {}", a.id, e.what());
    }
  }
}

void Daemon::Impl::publish_final(Job& job, const Plan& plan) {
  msg::RequestStatus s;
  s.request_id = job.request_id;
  s.client_id = job.client_id;
  s.server_id = config.server_id;
  s.workspace = job.workspace_name;
  s.state = plan.status == Status::kSolved      ? mrmp_msg_STATE_SOLVED
            : plan.status == Status::kCancelled ? mrmp_msg_STATE_CANCELLED
                                                : mrmp_msg_STATE_FAILED;
  s.status = msg::to_msg(plan.status);
  if (plan.error) {
    s.error_code = plan.error->code;
    s.message = plan.error->message;
    s.agent = plan.error->agent;
  }
  s.elapsed_s = seconds_between(job.received, Clock::now());
  s.conflict_tree_nodes = plan.stats.conflict_tree_nodes;
  long vertices = 0;
  for (const auto& [id, n] : plan.stats.roadmap_vertices) vertices += n;
  s.roadmap_vertices = vertices;
  s.roadmap_growths = plan.stats.roadmap_growths;
  s.best_cost = plan.status == Status::kSolved ? plan.cost : 0.0;
  s.lower_bound = plan.lower_bound;
  if (plan.status != Status::kInvalidRequest) s.robots = job.robots;
  std::lock_guard<std::mutex> lock(job.status_mutex);
  job.finished = true;
  publish_status(s);
}

void Daemon::Impl::publish_progress() {
  std::vector<std::shared_ptr<Job>> running;
  {
    std::lock_guard<std::mutex> lock(queue_mutex);
    for (const auto& [id, job] : jobs) running.push_back(job);
  }
  for (const auto& job : running) {
    std::lock_guard<std::mutex> lock(job->status_mutex);
    if (!job->started || job->finished) continue;
    msg::RequestStatus s;
    s.request_id = job->request_id;
    s.client_id = job->client_id;
    s.server_id = config.server_id;
    s.workspace = job->workspace_name;
    s.state = mrmp_msg_STATE_PLANNING;
    s.elapsed_s = seconds_between(job->received, Clock::now());
    s.conflict_tree_nodes = job->progress.conflict_tree_nodes.load();
    s.roadmap_vertices = job->progress.roadmap_vertices.load();
    s.roadmap_growths = job->progress.roadmap_growths.load();
    s.best_cost = job->progress.best_cost.load();
    s.lower_bound = job->progress.lower_bound.load();
    publish_status(s);
  }
}

void Daemon::Impl::publish_status(const msg::RequestStatus& s) {
  try {
    auto m = msg::to_msg(s);
    dds_return_t rc = status_writer.try_write(m.get());
    if (rc < 0) spdlog::error("status of {}: write failed: {}", s.request_id, dds_strretcode(rc));
  } catch (const std::length_error& e) {
    spdlog::error("status of {} does not fit the wire type: {}", s.request_id, e.what());
  }
  if (s.final()) {
    std::lock_guard<std::mutex> lock(finished_mutex);
    finished_statuses.emplace_back(Clock::now(), s.request_id);
  }
}

void Daemon::Impl::expire_statuses() {
  const auto now = Clock::now();
  std::lock_guard<std::mutex> lock(finished_mutex);
  while (!finished_statuses.empty() &&
         seconds_between(finished_statuses.front().first, now) > config.status_retention_s) {
    mrmp_msg_RequestStatus key{};
    msg::set(key.request_id, finished_statuses.front().second, "request_id");
    status_writer.unregister(key);
    finished_statuses.pop_front();
  }
}

void Daemon::Impl::publish_server_status() {
  msg::ServerStatus s;
  s.server_id = config.server_id;
  s.version = kVersion;
  s.uptime_s = seconds_between(started, Clock::now());
  {
    std::lock_guard<std::mutex> lock(queue_mutex);
    s.queue_depth = static_cast<int>(queue.size());
  }
  s.queue_capacity = config.queue_capacity;
  s.workers = config.workers;
  s.busy_workers = busy_workers.load();
  s.requests_served = served.load();
  std::lock_guard<std::mutex> lock(workspaces_mutex);
  for (const auto& [name, ws] : workspaces) {
    if (s.workspaces.size() == 64) break;
    msg::WorkspaceInfo w;
    w.name = name;
    w.revision = ws->revision;
    w.models = ws->models;
    if (w.models.size() > 64) w.models.resize(64);
    std::lock_guard<std::mutex> info(ws->info_mutex);
    w.roadmaps = ws->roadmap_info;
    if (w.roadmaps.size() > 256) w.roadmaps.resize(256);
    s.workspaces.push_back(std::move(w));
  }
  try {
    auto m = msg::to_msg(s);
    server_writer.try_write(m.get());
  } catch (const std::length_error& e) {
    spdlog::error("server status does not fit the wire type: {}", e.what());
  }
}

void Daemon::Impl::stop_intake() {
  {
    std::lock_guard<std::mutex> lock(intake_mutex);
    intake_closing = true;
  }
  intake_cv.notify_all();
  if (intake_thread.joinable()) intake_thread.join();
}

void Daemon::Impl::shutdown() {
  stop_intake();
  std::vector<std::shared_ptr<Job>> queued;
  {
    std::lock_guard<std::mutex> lock(queue_mutex);
    closing = true;
    queued.assign(queue.begin(), queue.end());
    queue.clear();
    for (const auto& [id, job] : jobs) job->cancel.store(true);
    for (const auto& job : queued) jobs.erase(job->request_id);
  }
  queue_cv.notify_all();
  for (const auto& job : queued) {
    publish_final(*job, failed_plan(Status::kCancelled,
                                    PlanError{"shutdown", "the daemon is shutting down", ""}));
  }
  for (std::thread& t : workers) t.join();
  workers.clear();
  // Let readers acknowledge the final statuses and plans before the writers go.
  dds_wait_for_acks(status_writer.get(), DDS_SECS(2));
  dds_wait_for_acks(plan_writer.get(), DDS_SECS(2));
  spdlog::info("mrmpd {} stopped after {:.1f} s, {} requests served", config.server_id,
               seconds_between(started, Clock::now()), served.load());
}

namespace {

// A wire string cut to an identifier's length, for logs and statuses.
std::string bounded(const char* s) {
  std::string v = s ? s : "";
  if (v.size() > kMaxIdentifierLength) v.resize(kMaxIdentifierLength);
  return v;
}

// The daemon's top-level guard (issue 32): whatever a sample makes a handler
// throw ends as a typed error for its sender, never in std::terminate, and the
// daemon keeps serving.
template <class Handle, class Refuse>
void guarded(const char* what, Handle&& handle, Refuse&& refuse) {
  std::string code, message;
  try {
    handle();
    return;
  } catch (const std::bad_alloc&) {
    code = "out_of_memory";
    message = std::string("out of memory while handling a ") + what;
  } catch (const std::exception& e) {
    code = "internal_error";
    message = std::string("handling a ") + what + ": " + e.what();
  } catch (...) {
    code = "internal_error";
    message = std::string("handling a ") + what + ": unknown exception";
  }
  spdlog::error("{}: {}", code, message);
  try {
    refuse(code, message);
  } catch (const std::exception& e) {
    spdlog::error("{}: the error status could not be sent: {}", what, e.what());
  } catch (...) {
    spdlog::error("{}: the error status could not be sent", what);
  }
}

}  // namespace

Daemon::Daemon(DaemonConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}

Daemon::~Daemon() = default;

void Daemon::run(const std::atomic<bool>& stop) {
  Impl& d = *impl_;
  for (int i = 0; i < std::max(1, d.config.workers); ++i)
    d.workers.emplace_back([&d] { d.work(); });
  dds::WaitSet waitset(d.participant);
  dds::ReadCondition c_ws(d.workspace_reader), c_goal(d.goal_reader), c_req(d.request_reader),
      c_cancel(d.cancel_reader), c_ping(d.ping_reader);
  waitset.attach(c_ws, 1);
  waitset.attach(c_goal, 2);
  waitset.attach(c_req, 3);
  waitset.attach(c_cancel, 4);
  waitset.attach(c_ping, 5);
  spdlog::info("mrmpd {} serving: {} workspaces, {} workers, queue of {}", d.config.server_id,
               d.workspaces.size(), d.config.workers, d.config.queue_capacity);
  d.publish_server_status();
  auto next_status = Clock::now();
  auto next_progress = Clock::now();
  uint64_t last_served = 0;
  while (!stop.load()) {
    waitset.wait(std::chrono::milliseconds(20));
    d.ping_reader.take([&](const mrmp_msg_Ping& p, const dds_sample_info_t&) {
      dds_write(d.pong_writer.get(), &p);
    });
    d.workspace_reader.take([&](const mrmp_msg_WorkspaceSpec& m, const dds_sample_info_t&) {
      guarded(
          "workspace sample", [&] { d.on_workspace_sample(m); },
          [&](const std::string& code, const std::string& message) {
            d.workspace_failed(bounded(m.workspace), m.revision, code, message);
          });
    });
    d.goal_reader.take([&](const mrmp_msg_RobotGoal& m, const dds_sample_info_t&) {
      guarded(
          "robot goal", [&] { d.on_goal(msg::from_msg(m)); },
          [&](const std::string& code, const std::string& message) {
            spdlog::error("robot goal {}/{} dropped: {}: {}", bounded(m.workspace),
                          bounded(m.robot), code, message);
          });
    });
    d.cancel_reader.take([&](const mrmp_msg_CancelRequest& m, const dds_sample_info_t& info) {
      guarded(
          "cancel",
          [&] {
            d.on_cancel(m.request_id, m.client_id,
                        writer_participant(d.cancel_reader.get(), info.publication_handle));
          },
          [&](const std::string& code, const std::string& message) {
            spdlog::error("cancel of {} dropped: {}: {}", bounded(m.request_id), code, message);
          });
    });
    d.request_reader.take([&](const mrmp_msg_TeamRequest& m, const dds_sample_info_t& info) {
      guarded(
          "team request",
          [&] {
            d.on_request(msg::from_msg(m),
                         writer_participant(d.request_reader.get(), info.publication_handle));
          },
          [&](const std::string& code, const std::string& message) {
            msg::TeamRequest r;
            r.request_id = bounded(m.request_id);
            r.client_id = bounded(m.client_id);
            r.workspace = bounded(m.workspace);
            d.reject(r, mrmp_msg_STATUS_INTERNAL_ERROR, RequestError{code, message, ""});
          });
    });
    d.flush_batches(false);
    const auto now = Clock::now();
    if (now >= next_progress) {
      d.publish_progress();
      next_progress = now + milliseconds(static_cast<long>(d.config.progress_period_s * 1000));
    }
    const uint64_t served_now = d.served.load();
    if (now >= next_status || served_now != last_served) {
      last_served = served_now;
      d.publish_server_status();
      d.expire_statuses();
      d.expire_goals();
      next_status = now + milliseconds(static_cast<long>(d.config.status_period_s * 1000));
    }
  }
  spdlog::info("mrmpd {}: stopping", d.config.server_id);
  d.shutdown();
}

}  // namespace mrmp::server
