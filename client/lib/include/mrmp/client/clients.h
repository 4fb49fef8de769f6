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
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "mrmp/dds/topics.h"

namespace mrmp::client {

using std::chrono::milliseconds;

// One robot: publishes its goal on mrmp/robot_goal and receives its own plan
// from mrmp/plan (a late joiner gets the latest one). Once it has published a
// goal, it takes only plans that answer its latest goal (their goal_sequence),
// whichever daemon run made them, so a robot that stays up across a daemon
// restart gets the new daemon's plan for its next goal.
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
  bool accepts(const msg::RobotPlan& p) const;  // with mutex_ held
  std::string workspace_, robot_;
  uint32_t sequence_ = 0;  // of the latest goal published
  bool goal_published_ = false;
  dds::Participant participant_;
  dds::Topic<mrmp_msg_RobotGoal> goal_topic_;
  dds::Topic<mrmp_msg_RobotPlan> plan_topic_;
  dds::Writer<mrmp_msg_RobotGoal> goal_writer_;
  dds::Reader<mrmp_msg_RobotPlan> plan_reader_;
  mutable std::mutex mutex_;
  std::optional<msg::RobotPlan> latest_;
  std::function<void(const msg::RobotPlan&)> callback_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// A planner front end: team requests, their status, cancellation, servers,
// workspaces.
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
  // Publishes a workspace and waits until a daemon serves that revision.
  // Returns an error message, or nullopt on success.
  std::optional<std::string> apply_workspace(const msg::WorkspaceSpec& spec, milliseconds timeout);

  // Sends the request (a request id is made when empty) and returns its id.
  // Waits first until a daemon matched the request topic and the status
  // writer matched this client's reader, so that no status is missed.
  std::string submit(msg::TeamRequest request, milliseconds match_timeout = milliseconds(5000));
  // Follows the status of `request_id` until it is final or `timeout` passes;
  // `on_status` sees every update.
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
  LazyWriter<mrmp_msg_WorkspaceSpec> workspace_writer_;
  LazyWriter<mrmp_msg_TeamRequest> request_writer_;
  LazyWriter<mrmp_msg_CancelRequest> cancel_writer_;
  dds::Reader<mrmp_msg_RequestStatus> status_reader_;
  dds::Reader<mrmp_msg_ServerStatus> server_reader_;
  dds::Reader<mrmp_msg_RobotPlan> plan_reader_;
  std::map<std::string, msg::RequestStatus> statuses_;                   // latest per request
  std::map<std::pair<std::string, std::string>, msg::RobotPlan> plans_;  // (request, robot)
  void drain();
};

// A fresh id: prefix, host, pid and a counter.
std::string make_id(const std::string& prefix);

}  // namespace mrmp::client
