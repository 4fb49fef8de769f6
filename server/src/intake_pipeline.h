// How workspaces reach the daemon's Workspaces: its workspace files at
// start, then the ones saved in the state dir, then samples of
// mrmp/workspace. The checks and parsing are workspace_intake.h's; this
// runs them, samples on their own thread (assimp and urdfdom run there, off
// the I/O thread), and publishes a rejection for any workspace refused.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "config.h"
#include "mrmp/dds/topics.h"
#include "mrmp/store/roadmap_persistence.h"
#include "publisher.h"
#include "workspaces.h"

namespace mrmp::server {

class IntakePipeline {
 public:
  // `added` runs after a workspace from a sample or the state dir is served.
  IntakePipeline(const DaemonConfig& config, Workspaces& workspaces,
                 store::RoadmapPersistence& persistence, Publisher& publisher,
                 std::function<void()> added);
  ~IntakePipeline() { stop(); }
  IntakePipeline(const IntakePipeline&) = delete;
  IntakePipeline& operator=(const IntakePipeline&) = delete;

  // A workspace file of the config; throws on a bad file or past
  // max_workspaces. A workspace this daemon does not own is skipped (logged).
  void load_workspace_file(const std::string& path);
  // The workspaces saved in the state dir, but those a workspace file gave.
  void reload_saved_workspaces();
  // Starts the thread that parses samples; stop() ends it.
  void start();
  void stop();
  // I/O thread: checks a sample as it arrived and queues it for parsing.
  void on_workspace_sample(const mrmp_msg_WorkspaceSpec& m);

 private:
  // False (and nothing served) when it would pass max_workspaces.
  bool add_workspace(Scenario sc, uint64_t revision, const std::string& origin);
  void on_workspace(const msg::WorkspaceSpec& spec, bool from_disk);  // intake thread
  void intake();

  const DaemonConfig& config_;
  Workspaces& workspaces_;
  store::RoadmapPersistence& persistence_;
  Publisher& publisher_;
  std::function<void()> added_;

  // Workspace samples waiting to be parsed. At most kIntakeQueue; a newer
  // sample of a waiting workspace replaces it.
  static constexpr size_t kIntakeQueue = 4;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<msg::WorkspaceSpec> queue_;
  bool closing_ = false;
  std::thread thread_;
};

}  // namespace mrmp::server
