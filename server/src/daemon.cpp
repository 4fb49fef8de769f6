// The daemon's wiring: its parts (endpoints, workspaces, goal batching,
// publisher, scheduler, intake) and the I/O thread's loop that hands each
// input sample to its part and runs the periodic duties.
#include "daemon.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <new>
#include <variant>

#include "clock.h"
#include "endpoints.h"
#include "goal_batcher.h"
#include "intake_pipeline.h"
#include "job.h"
#include "mrmp/core/identifier.h"
#include "mrmp/dds/partitions.h"
#include "mrmp/store/roadmap_persistence.h"
#include "publisher.h"
#include "scheduler.h"
#include "state_dir.h"
#include "wire_checks.h"
#include "workspaces.h"

namespace mrmp::server {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

namespace {

constexpr const char* kVersion = "0.1.0";

// The GUID of the participant whose writer wrote a sample, as hex; empty
// when the writer is no longer known.
std::string writer_participant(dds_entity_t reader, dds_instance_handle_t publication) {
  return dds::participant_of_publication(reader, publication);
}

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

// The roadmap store of the state dir, opened once the run is announced.
std::unique_ptr<store::RoadmapPersistence> open_store(const DaemonConfig& config, uint64_t epoch) {
  spdlog::info("mrmpd {}: state dir {}, epoch {}", config.server_id, config.state_dir, epoch);
  return std::make_unique<store::RoadmapPersistence>(fs::path(config.state_dir) / "roadmaps");
}

}  // namespace

struct Daemon::Impl {
  explicit Impl(DaemonConfig c);

  // Why a sample naming `workspace` is refused by a daemon that does not own it.
  std::string not_owned(const std::string& workspace) const;

  // I/O thread.
  void on_request(const msg::TeamRequest& r, const std::string& requester);
  void take_samples();
  void publish_server_status();
  void shutdown();

  DaemonConfig config;
  StateDirLock state_lock;  // before anything else: a second daemon stops here
  uint64_t epoch;           // this run's, on config.state_dir
  Clock::time_point started = Clock::now();

  Endpoints dds;
  std::unique_ptr<store::RoadmapPersistence> persistence;  // state_dir/roadmaps
  Workspaces workspaces;
  GoalBatcher goals;
  Publisher publisher;
  Scheduler scheduler;
  // Last: its thread stops, when run() never got to shutdown(), before the
  // parts it uses go.
  IntakePipeline intake;
};

Daemon::Impl::Impl(DaemonConfig c)
    : config(with_defaults(std::move(c))),
      state_lock(config.state_dir, config.server_id),
      epoch(next_epoch(config.state_dir)),
      dds(config.liveliness_lease_s, config.owns),
      persistence(open_store(config, epoch)),
      goals(config),
      publisher(config, epoch, dds),
      scheduler(config, *persistence, publisher),
      intake(config, workspaces, *persistence, publisher, [this] { publish_server_status(); }) {
  for (const std::string& f : config.workspace_files) intake.load_workspace_file(f);
  intake.reload_saved_workspaces();
  intake.start();
}

void Daemon::Impl::on_request(const msg::TeamRequest& r, const std::string& requester) {
  if (auto e = check_request_ids(r)) {
    // The status goes out under the request id as given (a bounded string on
    // the wire); nothing of the request is kept.
    return publisher.reject(r, mrmp_msg_STATUS_INVALID_REQUEST, *e);
  }
  spdlog::info("request {} from '{}': workspace '{}', {} agents{}", r.request_id, r.client_id,
               r.workspace, r.agents.size(), r.team_id.empty() ? "" : ", team " + r.team_id);
  if (r.request_id.empty()) {
    spdlog::warn("request without a request_id from '{}' ignored", r.client_id);
    return;
  }
  if (!owns(config, r.workspace)) {
    // Only a sample written in an owned workspace's partition naming another
    // workspace gets here: Cyclone routes every other one to its owner.
    return publisher.reject(r, mrmp_msg_STATUS_INVALID_REQUEST,
                            WireError{"unknown_workspace", not_owned(r.workspace), ""});
  }
  if (scheduler.contains(r.request_id)) {
    spdlog::warn("request {} is already queued or running; the duplicate is ignored", r.request_id);
    return;
  }
  auto resolved = resolve(r, workspaces, goals.goals());
  if (auto* e = std::get_if<WireError>(&resolved)) {
    return publisher.reject(r, mrmp_msg_STATUS_INVALID_REQUEST, *e);
  }
  auto job = std::get<std::shared_ptr<Job>>(resolved);
  job->requester = requester;
  scheduler.enqueue(std::move(job));
}

std::string Daemon::Impl::not_owned(const std::string& workspace) const {
  std::string list;
  for (const std::string& w : config.owns) list += (list.empty() ? "" : ", ") + w;
  return "mrmpd " + config.server_id + " does not own workspace '" + workspace + "' (it owns " +
         list + "); the sample came in another workspace's partition";
}

void Daemon::Impl::publish_server_status() {
  msg::ServerStatus s;
  s.server_id = config.server_id;
  s.version = kVersion;
  s.uptime_s = seconds_between(started, Clock::now());
  s.queue_depth = scheduler.queue_depth();
  s.queue_capacity = config.queue_capacity;
  s.workers = config.workers;
  s.busy_workers = scheduler.busy_workers();
  s.requests_served = scheduler.served();
  s.owns = owns_for_status(config);
  workspaces.publish_info([&](std::vector<msg::WorkspaceInfo> info) {
    s.workspaces = std::move(info);
    publisher.publish_server_status(s);
  });
}

void Daemon::Impl::take_samples() {
  dds.ping_reader.take([&](const mrmp_msg_Ping& p, const dds_sample_info_t&) {
    dds_write(dds.pong_writer.get(), &p);
  });
  dds.workspace_reader.take([&](const mrmp_msg_WorkspaceSpec& m, const dds_sample_info_t&) {
    guarded(
        "workspace sample", [&] { intake.on_workspace_sample(m); },
        [&](const std::string& code, const std::string& message) {
          publisher.workspace_failed(bounded(m.workspace), m.revision, code, message);
        });
  });
  dds.goal_reader.take([&](const mrmp_msg_RobotGoal& m, const dds_sample_info_t&) {
    guarded(
        "robot goal",
        [&] {
          msg::RobotGoal g = msg::from_msg(m);
          if (!owns(config, g.workspace)) {
            spdlog::warn("robot goal {}/{} dropped: {}", bounded(m.workspace), bounded(m.robot),
                         not_owned(bounded(m.workspace)));
            return;
          }
          goals.on_goal(g);
        },
        [&](const std::string& code, const std::string& message) {
          spdlog::error("robot goal {}/{} dropped: {}: {}", bounded(m.workspace), bounded(m.robot),
                        code, message);
        });
  });
  dds.cancel_reader.take([&](const mrmp_msg_CancelRequest& m, const dds_sample_info_t& info) {
    guarded(
        "cancel",
        [&] {
          scheduler.cancel(m.request_id, m.client_id,
                           writer_participant(dds.cancel_reader.get(), info.publication_handle));
        },
        [&](const std::string& code, const std::string& message) {
          spdlog::error("cancel of {} dropped: {}: {}", bounded(m.request_id), code, message);
        });
  });
  dds.request_reader.take([&](const mrmp_msg_TeamRequest& m, const dds_sample_info_t& info) {
    guarded(
        "team request",
        [&] {
          on_request(msg::from_msg(m),
                     writer_participant(dds.request_reader.get(), info.publication_handle));
        },
        [&](const std::string& code, const std::string& message) {
          msg::TeamRequest r;
          r.request_id = bounded(m.request_id);
          r.client_id = bounded(m.client_id);
          r.workspace = bounded(m.workspace);
          publisher.reject(r, mrmp_msg_STATUS_INTERNAL_ERROR, WireError{code, message, ""});
        });
  });
}

void Daemon::Impl::shutdown() {
  intake.stop();
  scheduler.shutdown();
  // Let readers acknowledge the final statuses and plans before the writers go.
  publisher.wait_for_acks();
  spdlog::info("mrmpd {} stopped after {:.1f} s, {} requests served", config.server_id,
               seconds_between(started, Clock::now()), scheduler.served());
}

Daemon::Daemon(DaemonConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}

Daemon::~Daemon() = default;

void Daemon::run(const std::atomic<bool>& stop) {
  Impl& d = *impl_;
  d.scheduler.start_workers(d.config.workers);
  dds::WaitSet waitset(d.dds.participant);
  dds::ReadCondition c_ws(d.dds.workspace_reader), c_goal(d.dds.goal_reader),
      c_req(d.dds.request_reader), c_cancel(d.dds.cancel_reader), c_ping(d.dds.ping_reader);
  waitset.attach(c_ws, 1);
  waitset.attach(c_goal, 2);
  waitset.attach(c_req, 3);
  waitset.attach(c_cancel, 4);
  waitset.attach(c_ping, 5);
  spdlog::info("mrmpd {} serving: {} workspaces, {} workers, queue of {}", d.config.server_id,
               d.workspaces.size(), d.config.workers, d.config.queue_capacity);
  std::string owned;
  for (const std::string& w : owns_for_status(d.config)) owned += (owned.empty() ? "" : ", ") + w;
  spdlog::info("mrmpd {} owns {} (partitions {})", d.config.server_id, owned,
               d.config.owns.empty() ? dds::kEveryWorkspacePartition
                                     : std::string(dds::kWorkspacePartitionPrefix) + "<name>");
  d.publish_server_status();
  auto next_status = Clock::now();
  auto next_progress = Clock::now();
  uint64_t last_served = 0;
  while (!stop.load()) {
    waitset.wait(std::chrono::milliseconds(20));
    d.take_samples();
    d.goals.flush_batches(false, d.workspaces,
                          [&](const msg::TeamRequest& r) { d.on_request(r, ""); });
    const auto now = Clock::now();
    if (now >= next_progress) {
      d.publisher.publish_progress(d.scheduler.jobs());
      next_progress = now + milliseconds(static_cast<long>(d.config.progress_period_s * 1000));
    }
    const uint64_t served_now = d.scheduler.served();
    if (now >= next_status || served_now != last_served) {
      last_served = served_now;
      d.publish_server_status();
      d.publisher.expire_statuses();
      d.goals.expire_goals();
      next_status = now + milliseconds(static_cast<long>(d.config.status_period_s * 1000));
    }
  }
  spdlog::info("mrmpd {}: stopping", d.config.server_id);
  d.shutdown();
}

}  // namespace mrmp::server
