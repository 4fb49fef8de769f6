#include "mrmp/client/clients.h"

#include <unistd.h>

#include <map>
#include <random>

namespace mrmp::client {

namespace {

using Clock = std::chrono::steady_clock;

// Polls `done` every few milliseconds until it returns true or `timeout` passes.
template <class F>
bool poll_until(milliseconds timeout, F&& done) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (done()) return true;
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
}

}  // namespace

bool FirstAnswer::accept(const std::string& key, const std::string& server_id) {
  auto it = server_.find(key);
  if (it != server_.end()) return it->second == server_id;
  server_.emplace(key, server_id);
  order_.push_back(key);
  while (order_.size() > capacity_) {
    server_.erase(order_.front());
    order_.pop_front();
  }
  return true;
}

std::string FirstAnswer::server_of(const std::string& key) const {
  auto it = server_.find(key);
  return it == server_.end() ? std::string() : it->second;
}

std::string make_id(const std::string& prefix) {
  static std::atomic<long> counter{0};
  char host[128] = {0};
  gethostname(host, sizeof(host) - 1);
  const auto now = std::chrono::duration_cast<std::chrono::milliseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  std::string id = prefix + "-" + host + "-" + std::to_string(getpid()) + "-" +
                   std::to_string(now % 100000000) + "-" + std::to_string(++counter);
  if (id.size() > 64) id = id.substr(id.size() - 64);
  return id;
}

RobotClient::RobotClient(std::string workspace, std::string robot)
    : workspace_(std::move(workspace)),
      robot_(std::move(robot)),
      // A random first sequence number: a restarted robot's first goal never
      // matches a plan the daemon still holds for the previous run's goals.
      sequence_(static_cast<uint32_t>(std::random_device{}())),
      participant_(),
      goal_topic_(participant_, dds::robot_goal_qos()),
      plan_topic_(participant_, dds::plan_qos()),
      publisher_(participant_, {dds::workspace_partition(workspace_)}),
      subscriber_(participant_, {dds::workspace_partition(workspace_)}),
      goal_writer_(publisher_, goal_topic_, dds::robot_goal_qos()),
      plan_reader_(subscriber_, plan_topic_, dds::plan_qos()) {
  thread_ = std::thread([this] {
    dds::WaitSet ws(participant_);
    dds::ReadCondition cond(plan_reader_);
    ws.attach(cond, 1);
    while (!stop_.load()) {
      ws.wait(milliseconds(50));
      poll();
    }
  });
}

RobotClient::~RobotClient() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void RobotClient::poll() {
  std::vector<msg::RobotPlan> received;
  plan_reader_.take([&](const mrmp_msg_RobotPlan& m, const dds_sample_info_t&) {
    if (workspace_ == m.workspace && robot_ == m.robot) received.push_back(msg::from_msg(m));
  });
  for (msg::RobotPlan& p : received) {
    std::function<void(const msg::RobotPlan&)> cb;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!accepts(p)) continue;
      latest_ = p;
      cb = callback_;
    }
    if (cb) cb(p);
  }
}

void RobotClient::publish_goal(const std::string& model, const Config& start, const Config& goal,
                               const std::string& team_id, std::optional<Pose> base) {
  msg::RobotGoal g;
  g.workspace = workspace_;
  g.robot = robot_;
  g.model = model;
  g.base = base;
  g.start = start;
  g.goal = goal;
  g.team_id = team_id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // 0 stands for "no goal" on mrmp/plan, so it is skipped when the counter wraps.
    if (++sequence_ == 0) ++sequence_;
    g.sequence_number = sequence_;
    goal_published_ = true;
  }
  auto m = msg::to_msg(g);
  goal_writer_.write(m.get());
}

bool RobotClient::accepts(const msg::RobotPlan& p) {
  // After a goal, only a plan of the request that answered it: a plan for an
  // earlier goal, delivered late, never replaces it.
  if (goal_published_ && p.goal_sequence != sequence_) return false;
  // One daemon's answer to each goal (to each request before a goal): a
  // second daemon that also planned it is ignored, so the robot never mixes
  // plans of one team made on two daemons' roadmaps.
  const std::string key =
      goal_published_ ? "goal:" + std::to_string(p.goal_sequence) : "request:" + p.request_id;
  if (!answers_.accept(key, p.server_id)) return false;
  if (!latest_) return true;
  if (goal_published_ && latest_->goal_sequence != sequence_) return true;
  // Revisions rise on one daemon's state dir across its restarts (the epoch
  // is in their high bits); another daemon's plan is newer by arrival.
  if (p.server_id != latest_->server_id) return true;
  return p.plan_revision > latest_->plan_revision;
}

std::optional<msg::RobotPlan> RobotClient::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::optional<msg::RobotPlan> RobotClient::wait_for_plan(milliseconds timeout,
                                                         uint64_t newer_than) {
  std::optional<msg::RobotPlan> out;
  poll_until(timeout, [&] {
    std::lock_guard<std::mutex> lock(mutex_);
    if (latest_ && latest_->plan_revision > newer_than) out = latest_;
    return out.has_value();
  });
  return out;
}

void RobotClient::on_plan(std::function<void(const msg::RobotPlan&)> f) {
  std::lock_guard<std::mutex> lock(mutex_);
  callback_ = std::move(f);
}

bool RobotClient::wait_for_daemon(milliseconds timeout) const {
  return poll_until(timeout, [&] { return goal_writer_.matched() > 0; });
}

TeamClient::TeamClient(std::string client_id)
    : client_id_(client_id.empty() ? make_id("client") : std::move(client_id)),
      participant_(),
      status_topic_(participant_, dds::request_status_qos()),
      server_topic_(participant_, dds::server_status_qos(milliseconds(2000))),
      plan_topic_(participant_, dds::plan_qos()),
      status_reader_(participant_, status_topic_, dds::request_status_qos()),
      // The reader asks for no liveliness lease of its own: any lease a daemon offers matches.
      server_reader_(participant_, server_topic_,
                     dds::Qos().reliable().transient_local().keep_last(1)) {}

TeamClient::~TeamClient() = default;

TeamClient::Link::Link(const dds::Participant& p, const std::string& partition,
                       const dds::Topic<mrmp_msg_RequestStatus>& status_topic,
                       const dds::Topic<mrmp_msg_RobotPlan>& plan_topic)
    : publisher(p, {partition}),
      subscriber(p, {partition}),
      status(subscriber, status_topic, dds::request_status_qos()),
      // Deeper than the writer's KEEP_LAST 1: plans of this client's requests
      // must not be replaced by a later request's plans for the same robots
      // before they are read (history depth is not a request/offer policy).
      plan(subscriber, plan_topic, dds::plan_qos().keep_last(256)) {}

TeamClient::Link& TeamClient::link(const std::string& workspace) {
  auto it = links_.find(workspace);
  if (it != links_.end()) return *it->second;
  const std::string partition =
      workspace.empty() ? dds::kEveryWorkspacePartition : dds::workspace_partition(workspace);
  auto made = std::make_unique<Link>(participant_, partition, status_topic_, plan_topic_);
  return *links_.emplace(workspace, std::move(made)).first->second;
}

// Created on first use: under DDS Security a robot's identity may not write
// these topics, and reading status needs none of them.
const dds::Writer<mrmp_msg_TeamRequest>& TeamClient::request_writer(Link& l) {
  if (!request_topic_) {
    request_topic_ =
        std::make_unique<dds::Topic<mrmp_msg_TeamRequest>>(participant_, dds::team_request_qos());
  }
  if (!l.request) {
    l.request = std::make_unique<dds::Writer<mrmp_msg_TeamRequest>>(l.publisher, *request_topic_,
                                                                    dds::team_request_qos());
  }
  return *l.request;
}

const dds::Writer<mrmp_msg_WorkspaceSpec>& TeamClient::workspace_writer(Link& l) {
  if (!workspace_topic_) {
    workspace_topic_ =
        std::make_unique<dds::Topic<mrmp_msg_WorkspaceSpec>>(participant_, dds::workspace_qos());
  }
  if (!l.workspace) {
    l.workspace = std::make_unique<dds::Writer<mrmp_msg_WorkspaceSpec>>(
        l.publisher, *workspace_topic_, dds::workspace_qos());
  }
  return *l.workspace;
}

void TeamClient::take_status(const mrmp_msg_RequestStatus& m) {
  msg::RequestStatus s = msg::from_msg(m);
  // One daemon's answer per request: the first final status (or plan)
  // decides whose; until then progress from any daemon is shown, so that a
  // request re-sent after its daemon died is answered by the next one.
  if (s.final()) {
    if (!answers_.accept(s.request_id, s.server_id)) return;
  } else {
    const std::string owner = answers_.server_of(s.request_id);
    if (!owner.empty() && owner != s.server_id) return;
  }
  auto it = statuses_.find(s.request_id);
  // A final status is never replaced by an older progress update.
  if (it != statuses_.end() && it->second.final() && !s.final()) return;
  statuses_[s.request_id] = std::move(s);
}

void TeamClient::drain() {
  auto status = [&](const mrmp_msg_RequestStatus& m, const dds_sample_info_t&) { take_status(m); };
  status_reader_.take(status);
  for (auto& [name, l] : links_) {
    l->status.take(status);
    l->plan.take([&](const mrmp_msg_RobotPlan& m, const dds_sample_info_t&) {
      msg::RobotPlan p = msg::from_msg(m);
      if (!answers_.accept(p.request_id, p.server_id)) return;
      plans_[{p.request_id, p.robot}] = std::move(p);
    });
  }
}

std::vector<msg::ServerStatus> TeamClient::servers(milliseconds timeout) {
  std::vector<msg::ServerStatus> out;
  poll_until(timeout, [&] {
    out.clear();
    server_reader_.read([&](const mrmp_msg_ServerStatus& m, const dds_sample_info_t& info) {
      if (info.instance_state == DDS_IST_ALIVE) out.push_back(msg::from_msg(m));
    });
    return !out.empty();
  });
  return out;
}

std::optional<msg::ServerStatus> TeamClient::wait_for_server(milliseconds timeout) {
  auto all = servers(timeout);
  if (all.empty()) return std::nullopt;
  return all.front();
}

std::optional<msg::ServerStatus> TeamClient::wait_for_server(const std::string& server_id,
                                                             milliseconds timeout) {
  std::optional<msg::ServerStatus> found;
  poll_until(timeout, [&] {
    server_reader_.read([&](const mrmp_msg_ServerStatus& m, const dds_sample_info_t& info) {
      if (info.instance_state == DDS_IST_ALIVE && server_id == m.server_id)
        found = msg::from_msg(m);
    });
    return found.has_value();
  });
  return found;
}

std::optional<msg::ServerStatus> TeamClient::wait_for_owner(const std::string& workspace,
                                                            milliseconds timeout) {
  const auto& writer = request_writer(link(workspace));
  std::optional<msg::ServerStatus> found;
  poll_until(timeout, [&] {
    // A live daemon (its server_status alive) whose request reader is in the
    // partition: a daemon that was killed stays matched until its lease ends.
    const auto readers = dds::matched_reader_participants(writer.get());
    server_reader_.read([&](const mrmp_msg_ServerStatus& m, const dds_sample_info_t& info) {
      if (found || info.instance_state != DDS_IST_ALIVE) return;
      const std::string p =
          dds::participant_of_publication(server_reader_.get(), info.publication_handle);
      if (!p.empty() && readers.count(p)) found = msg::from_msg(m);
    });
    return found.has_value();
  });
  return found;
}

std::optional<std::string> TeamClient::apply_workspace(const msg::WorkspaceSpec& spec,
                                                       milliseconds timeout) {
  if (auto p = dds::partition_problem(spec.workspace)) return "invalid_identifier: " + *p;
  auto m = msg::to_msg(spec);
  const auto& writer = workspace_writer(link(spec.workspace));
  if (!poll_until(timeout, [&] { return writer.matched() > 0; })) {
    return "unknown_workspace: no daemon owns workspace '" + spec.workspace +
           "' (none reads partition " + dds::workspace_partition(spec.workspace) + ")";
  }
  writer.write(m.get());
  // The daemon's status key for a workspace, cut to the wire's 64 characters.
  const std::string tag = ("workspace:" + spec.workspace).substr(0, 64);
  std::optional<std::string> error;
  bool served = poll_until(timeout, [&] {
    drain();
    auto it = statuses_.find(tag);
    if (it != statuses_.end() && it->second.state == mrmp_msg_STATE_FAILED) {
      error = it->second.error_code + ": " + it->second.message;
      statuses_.erase(it);
      return true;
    }
    bool found = false;
    server_reader_.read([&](const mrmp_msg_ServerStatus& s, const dds_sample_info_t& info) {
      if (info.instance_state != DDS_IST_ALIVE) return;
      for (uint32_t i = 0; i < s.workspaces._length; ++i) {
        if (spec.workspace == s.workspaces._buffer[i].name &&
            s.workspaces._buffer[i].revision == spec.revision)
          found = true;
      }
    });
    return found;
  });
  if (error) return error;
  if (!served) return "no daemon reported serving the workspace within the timeout";
  return std::nullopt;
}

std::string TeamClient::submit(msg::TeamRequest request, milliseconds match_timeout) {
  if (request.request_id.empty()) request.request_id = make_id("req");
  request.client_id = client_id_;
  auto m = msg::to_msg(request);
  // The owner must be live and read the request in the workspace's partition:
  // a request sent only to a killed daemon would be lost.
  if (!wait_for_owner(request.workspace, match_timeout)) {
    throw std::runtime_error("no live daemon reads mrmp/team_request in partition " +
                             dds::workspace_partition(request.workspace) + " within " +
                             std::to_string(match_timeout.count()) + " ms");
  }
  request_workspace_[request.request_id] = request.workspace;
  request_writer(link(request.workspace)).write(m.get());
  return request.request_id;
}

std::optional<msg::RequestStatus> TeamClient::wait(
    const std::string& request_id, milliseconds timeout,
    const std::function<void(const msg::RequestStatus&)>& on_status) {
  std::optional<msg::RequestStatus> last;
  // Its workspace's partition, or every one's for a request sent by another client.
  auto sent = request_workspace_.find(request_id);
  Link& l = link(sent == request_workspace_.end() ? "" : sent->second);
  dds::WaitSet ws(participant_);
  dds::ReadCondition cond(status_reader_), in_partition(l.status);
  ws.attach(cond, 1);
  ws.attach(in_partition, 2);
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    drain();
    auto it = statuses_.find(request_id);
    if (it != statuses_.end()) {
      const bool changed =
          !last || last->state != it->second.state || last->elapsed_s != it->second.elapsed_s;
      last = it->second;
      if (changed && on_status) on_status(*last);
      if (last->final()) return last;
    }
    ws.wait(milliseconds(50));
  }
  return last && last->final() ? last : std::nullopt;
}

std::vector<msg::RobotPlan> TeamClient::plans(const msg::RequestStatus& status,
                                              milliseconds timeout) {
  std::vector<msg::RobotPlan> out;
  poll_until(timeout, [&] {
    drain();
    out.clear();
    for (const std::string& robot : status.robots) {
      auto it = plans_.find({status.request_id, robot});
      if (it == plans_.end()) return false;
      out.push_back(it->second);
    }
    return true;
  });
  return out;
}

void TeamClient::cancel(const std::string& request_id) {
  mrmp_msg_CancelRequest m{};
  msg::set(m.request_id, request_id, "request_id");
  msg::set(m.client_id, client_id_, "client_id");
  const auto& writer = cancel_writer_.get(participant_, dds::cancel_qos());
  poll_until(milliseconds(2000), [&] { return writer.matched() > 0; });
  writer.write(m);
}

}  // namespace mrmp::client
