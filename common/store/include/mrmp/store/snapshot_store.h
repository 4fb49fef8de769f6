// Crash-safe persistent roadmap snapshots in one directory (the daemon's
// --state-dir). Each key has at most two snapshots: `<key>.roadmap`, the last
// completed one, and `<key>.roadmap.prev`, the one before. A save writes a
// hidden temporary file in the same directory, fsyncs it, hard-links the
// current snapshot to `.prev`, renames the temporary file over the current one
// and fsyncs the directory, so that after a crash at any point the current
// snapshot is the last completed save or the one before, never a partial file.
// (A crash between the link and the rename leaves `.prev` and the current
// snapshot the same file.)
//
// Loading never throws: a damaged file is renamed aside as `*.corrupt` (a UTC
// timestamp appended if one exists), logged, and the caller rebuilds; the
// previous snapshot is used when the current one cannot be.
//
// One process owns the directory (stale temporary files of a crashed writer
// are removed when a store is opened). Methods are thread-safe (serialized).
// A writer should ignore SIGXFSZ so that exceeding RLIMIT_FSIZE is reported as
// EFBIG rather than killing the process.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mrmp/store/file_format.h"
#include "mrmp/store/snapshot.h"

namespace spdlog {
class logger;
}

namespace mrmp::store {

namespace detail {
enum class CrashWrite;  // the test-only crash points (crash_points.h) of a write
}

struct StoreOptions {
  // Files larger than this are quarantined unread; snapshots that would be
  // larger are not written.
  uint64_t max_file_bytes = uint64_t{256} << 20;
  // Keep the snapshot before the last as `<key>.roadmap.prev`.
  bool keep_previous = true;
  // Make `.prev` a hard link to the current snapshot before renaming the new
  // one in, so that the current name is never missing. false (or a file system
  // without hard links): rename the current snapshot to `.prev`, and a crash
  // between the two renames leaves only `.prev`, which load() then uses.
  bool link_previous = true;
  // nullptr: spdlog's default logger.
  std::shared_ptr<spdlog::logger> logger;
};

enum class LoadStatus {
  kLoaded,                 // snapshot set; signatures match
  kMissing,                // no snapshot for this key: build
  kQuarantined,            // damaged; renamed aside: rebuild
  kDiscardedModelChanged,  // model, mounting or time step differ: rebuild
  kObstaclesChanged,       // snapshot set, every element kUnknown: revalidate
  kError,                  // could not be read (I/O error, not damage): rebuild
};
const char* to_string(LoadStatus s);

struct LoadResult {
  LoadStatus status = LoadStatus::kMissing;
  std::optional<RoadmapSnapshot> snapshot;  // kLoaded, kObstaclesChanged
  std::optional<Corruption> corruption;     // kQuarantined: what was wrong
  bool from_previous = false;               // the snapshot is `<key>.roadmap.prev`
  std::string message;                      // why, as logged

  // False: the caller builds a new roadmap.
  bool usable() const { return snapshot.has_value(); }
};

struct SaveResult {
  bool ok = false;
  int error_code = 0;  // errno of the failed call (ENOSPC, EFBIG, EIO, ...), or EINVAL
  std::string message;
  uint64_t bytes = 0;  // file size written

  explicit operator bool() const { return ok; }
};

// One line of `mrmp roadmap list`.
struct StoredRoadmapInfo {
  std::string key;
  RoadmapOwner owner;
  int vertices = 0;
  long edges = 0;
  int components = 0;
  uint64_t file_bytes = 0;
  int64_t mtime_unix_ms = 0;
  bool has_previous = false;
  bool from_previous = false;  // no current snapshot: the figures are the previous one's
  std::string error;  // non-empty: the file does not decode (it is not quarantined by list())
};

class SnapshotStore {
 public:
  // Creates `dir` if needed and removes stale temporary files. Throws
  // std::system_error if the directory cannot be created or opened.
  explicit SnapshotStore(std::filesystem::path dir, StoreOptions options = {});

  // Writes `snapshot` as the current snapshot of `key`, stamping
  // updated_unix_ms (and created_unix_ms if 0). On failure (bad key,
  // oversize, ENOSPC, EFBIG, EIO, ...) the previous files are untouched and the
  // temporary file is removed.
  SaveResult save(const std::string& key, const RoadmapSnapshot& snapshot);

  // The current snapshot of `key`, checked against `expected` (see LoadStatus);
  // falls back to the previous snapshot when the current one is missing,
  // damaged or of another model. Never throws.
  LoadResult load(const std::string& key, const Signatures& expected);

  // Other files of the directory (the plan memos): `name` must be a valid
  // key. Written as a snapshot is (temporary file, fsync, rename, fsync of the
  // directory) but without a previous copy; the file is replaced or untouched.
  SaveResult save_file(const std::string& name, const std::string& bytes);
  // The bytes of `name`; nullopt if it is missing (error empty) or cannot be
  // read (error says why).
  std::optional<std::string> read_file(const std::string& name, std::string* error) const;
  // Renames `name` aside as `*.corrupt`; returns the new path, empty on failure.
  std::string quarantine_file(const std::string& name);

  // Every key with a snapshot, sorted by key. Reads but never renames.
  std::vector<StoredRoadmapInfo> list() const;

  // Keys are 1 to 200 characters of [A-Za-z0-9._-], not starting with '.'.
  static bool valid_key(const std::string& key);
  std::filesystem::path current_path(const std::string& key) const;
  std::filesystem::path previous_path(const std::string& key) const;
  const std::filesystem::path& dir() const { return dir_; }
  const StoreOptions& options() const { return options_; }

 private:
  struct FileOutcome;
  FileOutcome load_file(const std::filesystem::path& path, const Signatures& expected);
  std::string quarantine(const std::filesystem::path& path);
  SaveResult fail(const std::string& key, int error_code, const std::string& what,
                  const std::filesystem::path& temp);
  // Creates `temp`, writes `bytes`, fsyncs and closes it; the failure, if any
  // (the temporary file removed). `write` names its crash points.
  std::optional<SaveResult> write_temp(const std::string& key, const std::filesystem::path& temp,
                                       const std::string& bytes, detail::CrashWrite write);
  bool sync_dir(int* error_code) const;
  spdlog::logger& log() const;

  std::filesystem::path dir_;
  StoreOptions options_;
  mutable std::mutex mutex_;
  uint64_t temp_counter_ = 0;
};

// A valid key for `owner`: sanitized workspace, model and agent names joined by
// '.', then 16 hex digits of a hash of the exact owner (names and mounting),
// so that different owners never share a key.
std::string key_for(const RoadmapOwner& owner);

}  // namespace mrmp::store
