// The daemon's roadmaps on disk: connects a workspace's RoadmapSet to the
// SnapshotStore. Roadmaps are loaded when a request first needs them (or
// eagerly at start-up), revalidated when only the obstacles changed, and
// saved after every request that changed them: copied while the workspace's
// planning lock is held (collect), written after it is released (write).
// Within a long request, each growth is checkpointed too: the planning thread
// copies the grown roadmap (checkpoint) and a background thread writes it, so
// that a crash mid-request loses at most the growth under way. Copies are
// numbered; a write never replaces a snapshot with an older copy.
// The workspace's plan memo (mrmp/core/plan_memo.h) is kept the same way, in
// one file per workspace (mrmp/store/plan_memo_file.h).
#pragma once

#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "mrmp/core/team.h"
#include "mrmp/store/snapshot_store.h"

namespace mrmp::store {

// The store key of a roadmap: its owner, and the time step its edges count in.
std::string persistence_key(const RoadmapOwner& owner, double time_step);

struct PersistenceCounters {
  long loaded = 0, revalidated = 0, discarded = 0, quarantined = 0;
  long saves = 0, save_errors = 0;
  long plans_loaded = 0, memo_quarantined = 0, memo_saves = 0;
  long checkpoints = 0;  // growth checkpoints written mid-request
  uint64_t bytes_written = 0;
};

class RoadmapPersistence {
 public:
  explicit RoadmapPersistence(std::filesystem::path dir, StoreOptions options = {});
  // Writes the checkpoints still queued, then stops the background writer.
  ~RoadmapPersistence();
  RoadmapPersistence(const RoadmapPersistence&) = delete;
  RoadmapPersistence& operator=(const RoadmapPersistence&) = delete;

  // Makes `set` look in the store for roadmaps it lacks, loads the plan memo
  // of its workspace into set->plans(), and checkpoints its growths.
  void attach(RoadmapSet* set);
  // Loads, now, every stored roadmap of `base`'s workspace for the models it
  // has, at `base.planner.time_step`. Returns how many were loaded.
  int preload(const Scenario& base, RoadmapSet* set);

  struct Pending {
    std::string key;
    RoadmapSnapshot snapshot;
    std::pair<int, long> size;  // the roadmap's (vertices, edges) when copied
    // Set instead of a roadmap: the encoded plan memo, `key` its file name.
    std::optional<std::string> memo;
    uint64_t memo_revision = 0;
    uint64_t seq = 0;  // copy order
  };
  // Snapshots of the roadmaps of `set` that changed since they were last
  // saved or loaded, and its plan memo if that changed. Call with the set's
  // planning lock held.
  std::vector<Pending> collect(const RoadmapSet& set);
  // Writes them (no lock needed). Errors are logged and counted; the previous
  // snapshots stay.
  void write(std::vector<Pending> pending);

  // Copies `prm` now (if it changed since it was last written) and queues
  // the copy for the background writer.
  void checkpoint(const Prm& prm);
  // Blocks until the background writer has written every queued checkpoint.
  void flush();

  PersistenceCounters counters() const;
  SnapshotStore& store() { return store_; }

 private:
  std::unique_ptr<Prm> load(const std::string& key,
                            const std::shared_ptr<const MountedRobot>& robot, double time_step,
                            std::shared_ptr<const MotionValidator> motion);
  SnapshotStore store_;
  mutable std::mutex mutex_;
  void load_memo(RoadmapSet* set);
  void writer_loop();
  Pending copy_of(const Prm& prm);                     // with mutex_ held
  std::map<std::string, std::pair<int, long>> sizes_;  // key -> (vertices, edges) on disk
  std::map<std::string, uint64_t> memo_revisions_;     // memo file -> PlanMemo revision on disk
  PersistenceCounters counters_;
  uint64_t copies_ = 0;                          // Pending::seq of the last copy
  std::map<std::string, uint64_t> written_seq_;  // key -> seq of the copy on disk
  std::mutex write_mutex_;                       // one write at a time, in seq order per key
  std::condition_variable queue_cv_;
  std::vector<Pending> queue_;  // checkpoints to write
  bool writing_ = false, stopping_ = false;
  std::thread writer_;
};

}  // namespace mrmp::store
