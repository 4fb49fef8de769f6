// The robot and team client API over mrmp's DDS topics.
//
//   RobotClient robot("warehouse-a", "agv-1");
//   robot.publish_goal("agv", start, goal, "team-7");
//   auto plan = robot.wait_for_plan(std::chrono::seconds(30));
//
//   TeamClient team("planner-ui");
//   auto server = team.wait_for_server(std::chrono::seconds(5));
//   std::string id = team.submit(request);
//   auto status = team.wait(id, std::chrono::seconds(60), on_progress);
//   auto plans = team.plans(*status, std::chrono::seconds(5));
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "mrmp/dds/partitions.h"
#include "mrmp/dds/topics.h"

namespace mrmp::client {

using std::chrono::milliseconds;

// One daemon's answer per request (two daemons that both own a workspace,
// by mistake or during a takeover, both answer): remembers which server
// answered each key (a request id, or a robot's goal) first, and refuses
// what another server sends for that key. Keeps the latest `capacity` keys.
class FirstAnswer {
 public:
  explicit FirstAnswer(size_t capacity = 4096) : capacity_(capacity) {}
  // True when `server_id` is the first server seen for `key`, or is that one.
  bool accept(const std::string& key, const std::string& server_id);
  // The server that answered `key` first, or empty.
  std::string server_of(const std::string& key) const;

 private:
  size_t capacity_;
  std::map<std::string, std::string> server_;
  std::deque<std::string> order_;  // keys, oldest first
};

// One robot: publishes its goal on mrmp/robot_goal and receives its own plan
// from mrmp/plan (a late joiner gets the latest one), both in its workspace's
// partition. Once it has published a goal, it takes only plans that answer
// its latest goal (their goal_sequence), whichever daemon run made them, so a
// robot that stays up across a daemon restart gets the new daemon's plan for
// its next goal; and only one daemon's answer to each goal (FirstAnswer).
// Throws dds::PartitionError when `workspace` cannot name a partition.
class RobotClient {
 public:
  RobotClient(std::string workspace, std::string robot);
  ~RobotClient();
  RobotClient(const RobotClient&) = delete;
  RobotClient& operator=(const RobotClient&) = delete;

  // Publishes (start, goal); an empty team_id asks for auto batching.
  void publish_goal(const std::string& model, const Config& start, const Config& goal,
                    const std::string& team_id = "", std::optional<Pose> base = std::nullopt);
  // The latest plan received so far, if any.
  std::optional<msg::RobotPlan> latest() const;
  // Waits for a plan with plan_revision > `newer_than` (0: any plan).
  std::optional<msg::RobotPlan> wait_for_plan(milliseconds timeout, uint64_t newer_than = 0);
  // Calls `f` from a background thread for every plan received from now on.
  void on_plan(std::function<void(const msg::RobotPlan&)> f);
  // True once the daemon's goal reader has matched this robot's writer.
  bool wait_for_daemon(milliseconds timeout) const;

 private:
  void poll();
  bool accepts(const msg::RobotPlan& p);  // with mutex_ held
  std::string workspace_, robot_;
  uint32_t sequence_ = 0;  // of the latest goal published
  bool goal_published_ = false;
  FirstAnswer answers_;  // by goal (or by request before any goal)
  dds::Participant participant_;
  dds::Topic<mrmp_msg_RobotGoal> goal_topic_;
  dds::Topic<mrmp_msg_RobotPlan> plan_topic_;
  dds::Publisher publisher_;    // the workspace's partition
  dds::Subscriber subscriber_;  // the same
  dds::Writer<mrmp_msg_RobotGoal> goal_writer_;
  dds::Reader<mrmp_msg_RobotPlan> plan_reader_;
  mutable std::mutex mutex_;
  std::optional<msg::RobotPlan> latest_;
  std::function<void(const msg::RobotPlan&)> callback_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// A planner front end: team requests, their status, cancellation, servers,
// workspaces. A request and a workspace go out in their workspace's
// partition, where only the daemon that owns it reads; their statuses and
// plans are read there (and, for samples that name no workspace partition,
// in the default one). Of each request it keeps one daemon's answer
// (FirstAnswer).
class TeamClient {
 public:
  explicit TeamClient(std::string client_id = "");
  ~TeamClient();
  TeamClient(const TeamClient&) = delete;
  TeamClient& operator=(const TeamClient&) = delete;
  const std::string& client_id() const { return client_id_; }

  // Live daemons (server_status with a live writer), waiting up to `timeout`
  // for the first one.
  std::vector<msg::ServerStatus> servers(milliseconds timeout);
  std::optional<msg::ServerStatus> wait_for_server(milliseconds timeout);
  // The live daemon whose server_id is `server_id`, waiting up to `timeout`.
  std::optional<msg::ServerStatus> wait_for_server(const std::string& server_id,
                                                   milliseconds timeout);
  // The live daemon that reads `workspace`'s partition (owns it), waiting up
  // to `timeout`; nullopt when none does. Throws dds::PartitionError.
  std::optional<msg::ServerStatus> wait_for_owner(const std::string& workspace,
                                                  milliseconds timeout);
  // Publishes a workspace and waits until a daemon serves that revision.
  // Returns an error message (e.g. "invalid_identifier: ..." for a name that
  // cannot name a partition), or nullopt on success.
  std::optional<std::string> apply_workspace(const msg::WorkspaceSpec& spec, milliseconds timeout);

  // Sends the request (a request id is made when empty) and returns its id.
  // Waits first until a live daemon reads the request topic in the
  // workspace's partition (statuses are TRANSIENT_LOCAL: the outcome is read
  // even when the daemon's status writer matches after). Throws
  // std::runtime_error when none does, dds::PartitionError for a workspace
  // name that cannot name a partition.
  std::string submit(msg::TeamRequest request, milliseconds match_timeout = milliseconds(5000));
  // Follows the status of `request_id` until it is final or `timeout` passes;
  // `on_status` sees every update. A request this client did not send is
  // followed in every workspace's partition.
  std::optional<msg::RequestStatus> wait(
      const std::string& request_id, milliseconds timeout,
      const std::function<void(const msg::RequestStatus&)>& on_status = nullptr);
  // The plans of a finished request, one per robot in `status.robots` order.
  std::vector<msg::RobotPlan> plans(const msg::RequestStatus& status, milliseconds timeout);
  void cancel(const std::string& request_id);

  const dds::Participant& participant() const { return participant_; }

 private:
  std::string client_id_;
  dds::Participant participant_;

  dds::Topic<mrmp_msg_RequestStatus> status_topic_;
  dds::Topic<mrmp_msg_ServerStatus> server_topic_;
  dds::Topic<mrmp_msg_RobotPlan> plan_topic_;
  // A workspace's partition (or every one's): its status and plan readers,
  // and this client's request and workspace writers, made on first use.
  struct Link {
    Link(const dds::Participant& p, const std::string& partition,
         const dds::Topic<mrmp_msg_RequestStatus>& status_topic,
         const dds::Topic<mrmp_msg_RobotPlan>& plan_topic);
    dds::Publisher publisher;
    dds::Subscriber subscriber;
    dds::Reader<mrmp_msg_RequestStatus> status;
    dds::Reader<mrmp_msg_RobotPlan> plan;
    std::unique_ptr<dds::Writer<mrmp_msg_TeamRequest>> request;
    std::unique_ptr<dds::Writer<mrmp_msg_WorkspaceSpec>> workspace;
  };
  // The link of `workspace` (throws dds::PartitionError), or of every
  // workspace (mrmp.ws.*) for an empty name.
  Link& link(const std::string& workspace);
  const dds::Writer<mrmp_msg_TeamRequest>& request_writer(Link& l);
  const dds::Writer<mrmp_msg_WorkspaceSpec>& workspace_writer(Link& l);
  std::map<std::string, std::unique_ptr<Link>> links_;    // by workspace, "" for every one
  std::map<std::string, std::string> request_workspace_;  // the requests sent, by id
  FirstAnswer answers_;                                   // by request id
  // Created on first use: under DDS Security a robot's identity may not
  // write these topics, and reading status needs none of them.
  template <class T>
  struct LazyWriter {
    std::unique_ptr<dds::Topic<T>> topic;
    std::unique_ptr<dds::Writer<T>> writer;
    const dds::Writer<T>& get(const dds::Participant& p, const dds::Qos& qos) {
      if (!writer) {
        topic = std::make_unique<dds::Topic<T>>(p, qos);
        writer = std::make_unique<dds::Writer<T>>(p, *topic, qos);
      }
      return *writer;
    }
  };
  std::unique_ptr<dds::Topic<mrmp_msg_WorkspaceSpec>> workspace_topic_;
  std::unique_ptr<dds::Topic<mrmp_msg_TeamRequest>> request_topic_;
  LazyWriter<mrmp_msg_CancelRequest> cancel_writer_;  // the default partition
  // The default partition: statuses of samples that name no partition of a
  // daemon (an invalid or unowned workspace), and every server status.
  dds::Reader<mrmp_msg_RequestStatus> status_reader_;
  dds::Reader<mrmp_msg_ServerStatus> server_reader_;
  std::map<std::string, msg::RequestStatus> statuses_;                   // latest per request
  std::map<std::pair<std::string, std::string>, msg::RobotPlan> plans_;  // (request, robot)
  void drain();
  void take_status(const mrmp_msg_RequestStatus& m);
};

// A fresh id: prefix, host, pid and a counter.
std::string make_id(const std::string& prefix);

}  // namespace mrmp::client
