#include "endpoints.h"

#include <chrono>

#include "mrmp/dds/partitions.h"

namespace mrmp::server {

using std::chrono::milliseconds;

Endpoints::Endpoints(double liveliness_lease_s, const std::vector<std::string>& owns)
    : participant(),
      workspace_topic(participant, dds::workspace_qos()),
      goal_topic(participant, dds::robot_goal_qos()),
      request_topic(participant, dds::team_request_qos()),
      plan_topic(participant, dds::plan_qos()),
      status_topic(participant, dds::request_status_qos()),
      cancel_topic(participant, dds::cancel_qos()),
      server_topic(participant, dds::server_status_qos(
                                    milliseconds(static_cast<long>(liveliness_lease_s * 1000)))),
      ping_topic(participant, dds::ping_qos()),
      pong_topic(participant, dds::ping_qos()),
      owned_inputs(participant, dds::owned_partitions(owns)),
      // Every reader's sample cache is bounded, whatever the writers send.
      // Instances are not: each request id stays an instance while its
      // writer lives, and at a max_instances limit Cyclone 0.10 blocks its
      // receive thread, so the daemon stopped hearing anyone after 1024
      // request ids (found by mrmp bench soak).
      workspace_reader(owned_inputs, workspace_topic,
                       dds::Qos(dds::workspace_qos()).resource_limits(4, DDS_LENGTH_UNLIMITED, 1)),
      goal_reader(owned_inputs, goal_topic,
                  dds::Qos(dds::robot_goal_qos()).resource_limits(4096, DDS_LENGTH_UNLIMITED, 1)),
      request_reader(
          owned_inputs, request_topic,
          dds::Qos(dds::team_request_qos()).resource_limits(1024, DDS_LENGTH_UNLIMITED, 16)),
      cancel_reader(participant, cancel_topic,
                    dds::Qos(dds::cancel_qos()).resource_limits(1024, DDS_LENGTH_UNLIMITED, 1)),
      ping_reader(participant, ping_topic,
                  dds::Qos(dds::ping_qos()).resource_limits(256, DDS_LENGTH_UNLIMITED, 1)),
      global_status_writer(participant, status_topic, dds::request_status_qos()),
      server_writer(
          participant, server_topic,
          dds::server_status_qos(milliseconds(static_cast<long>(liveliness_lease_s * 1000)))),
      pong_writer(dds::check(
          dds_create_writer(participant.get(), pong_topic.get(), dds::ping_qos().get(), nullptr),
          "create pong writer")) {}

}  // namespace mrmp::server
