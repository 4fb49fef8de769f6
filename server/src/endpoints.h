// The daemon's DDS entities: one participant, the topics of
// mrmp/dds/topics.h, a reader per input topic and a writer per output
// topic, created in this order when the daemon starts.
#pragma once

#include "mrmp/dds/topics.h"

namespace mrmp::server {

struct Endpoints {
  // `liveliness_lease_s`: the lease of mrmp/server_status.
  explicit Endpoints(double liveliness_lease_s);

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
};

}  // namespace mrmp::server
