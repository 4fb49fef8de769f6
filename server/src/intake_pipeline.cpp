#include "intake_pipeline.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <new>
#include <stdexcept>
#include <variant>
#include <vector>

#include "mrmp/core/identifier.h"
#include "mrmp/io/workspace_bundle.h"
#include "workspace_intake.h"

namespace mrmp::server {

IntakePipeline::IntakePipeline(const DaemonConfig& config, Workspaces& workspaces,
                               store::RoadmapPersistence& persistence, Publisher& publisher,
                               std::function<void()> added)
    : config_(config),
      workspaces_(workspaces),
      persistence_(persistence),
      publisher_(publisher),
      added_(std::move(added)) {}

void IntakePipeline::reload_saved_workspaces() {
  std::vector<std::string> errors;
  for (const msg::WorkspaceSpec& spec : saved_workspaces(config_.state_dir, &errors)) {
    if (!owns(config_, spec.workspace)) {
      spdlog::info("saved workspace '{}' not reloaded: this daemon does not own it",
                   spec.workspace);
      continue;
    }
    if (workspaces_.contains(spec.workspace)) {
      spdlog::info("saved workspace '{}' not reloaded: a workspace file of the config has it",
                   spec.workspace);
      continue;
    }
    on_workspace(spec, true);
  }
  for (const std::string& e : errors) spdlog::error("{}", e);
}

bool IntakePipeline::add_workspace(Scenario sc, uint64_t revision, const std::string& origin) {
  if (!workspaces_.has_room_for(sc.workspace.name, config_.max_workspaces)) return false;
  std::vector<std::string> models;
  for (const auto& [name, m] : sc.robot_models) models.push_back(name);
  const std::string name = sc.workspace.name;
  auto state = std::make_shared<WorkspaceState>(std::move(sc), revision, models);
  persistence_.attach(&state->roadmaps);
  const int loaded = persistence_.preload(state->base, &state->roadmaps);
  state->roadmap_info = roadmap_info_of(state->roadmaps);
  if (loaded > 0) {
    spdlog::info("workspace '{}': {} stored roadmaps loaded, {} vertices", name, loaded,
                 state->roadmaps.total_vertices());
  }
  // Its partition's writers before it shows as served: a client that sees
  // it on mrmp/server_status finds them.
  publisher_.open_workspace(name);
  workspaces_.put(std::move(state), origin);
  return true;
}

void IntakePipeline::load_workspace_file(const std::string& path) {
  Scenario sc = server::load_workspace_file(path, config_.intake);
  if (!owns(config_, sc.workspace.name)) {
    // One workspace list may serve every shard: each takes the ones it owns.
    spdlog::info("workspace file {}: workspace '{}' is not owned by this daemon; not served", path,
                 sc.workspace.name);
    return;
  }
  io::WorkspaceBundle b = io::read_bundle(path, false);  // its files were confined above
  if (!add_workspace(std::move(sc), b.revision, path)) {
    throw std::runtime_error(path + ": more workspaces than max_workspaces (" +
                             std::to_string(config_.max_workspaces) + ")");
  }
}

void IntakePipeline::on_workspace_sample(const mrmp_msg_WorkspaceSpec& m) {
  // Checked on the sample as it arrived, before a byte of it is copied.
  const std::string name = m.workspace;
  if (auto p = identifier_problem("workspace", name)) {
    return publisher_.workspace_failed(name, m.revision, "invalid_identifier", *p);
  }
  if (!owns(config_, name)) {
    // Written in an owned workspace's partition, naming another workspace.
    return publisher_.workspace_failed(name, m.revision, "unknown_workspace",
                                       "mrmpd " + config_.server_id + " does not own workspace '" +
                                           name +
                                           "'; the sample came in another workspace's partition");
  }
  const size_t bytes = sample_bytes(m);
  if (bytes > config_.intake.max_workspace_bytes) {
    return publisher_.workspace_failed(name, m.revision, "workspace_too_large",
                                       "the workspace sample carries " + std::to_string(bytes) +
                                           " bytes, over the daemon's limit of " +
                                           std::to_string(config_.intake.max_workspace_bytes));
  }
  if (workspaces_.has_revision(name, m.revision)) return;  // have it
  msg::WorkspaceSpec spec = msg::from_msg(m);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto same = std::find_if(queue_.begin(), queue_.end(),
                             [&](const msg::WorkspaceSpec& w) { return w.workspace == name; });
    if (same != queue_.end()) {
      *same = std::move(spec);
    } else if (queue_.size() >= kIntakeQueue) {
      return publisher_.workspace_failed(name, m.revision, "busy",
                                         "workspaces are arriving faster than they can be "
                                         "parsed; publish it again later");
    } else {
      queue_.push_back(std::move(spec));
    }
  }
  cv_.notify_one();
}

void IntakePipeline::start() {
  thread_ = std::thread([this] { intake(); });
}

void IntakePipeline::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void IntakePipeline::intake() {
  for (;;) {
    msg::WorkspaceSpec spec;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return closing_ || !queue_.empty(); });
      if (closing_) return;
      spec = std::move(queue_.front());
      queue_.pop_front();
    }
    on_workspace(spec, false);
  }
}

void IntakePipeline::on_workspace(const msg::WorkspaceSpec& spec, bool from_disk) {
  try {
    auto parsed = parse_workspace_sample(spec, config_.intake);
    if (auto* e = std::get_if<IntakeError>(&parsed)) {
      return publisher_.workspace_failed(spec.workspace, spec.revision, e->code, e->message);
    }
    // Saved before it is served: a restarted daemon serves it again.
    if (!from_disk) save_workspace(config_.state_dir, spec);
    if (!add_workspace(std::move(std::get<Scenario>(parsed)), spec.revision,
                       from_disk ? "saved in the state dir" : "mrmp/workspace")) {
      return publisher_.workspace_failed(spec.workspace, spec.revision, "resource_limit",
                                         "the daemon serves " +
                                             std::to_string(config_.max_workspaces) +
                                             " workspaces already (max_workspaces)");
    }
    added_();
  } catch (const std::bad_alloc&) {
    publisher_.workspace_failed(spec.workspace, spec.revision, "out_of_memory",
                                "out of memory while parsing the workspace");
  } catch (const std::exception& e) {
    publisher_.workspace_failed(spec.workspace, spec.revision, "internal_error", e.what());
  } catch (...) {
    publisher_.workspace_failed(spec.workspace, spec.revision, "internal_error",
                                "unknown exception");
  }
}

}  // namespace mrmp::server
