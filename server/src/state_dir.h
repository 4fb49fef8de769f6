// The daemon's state dir: where it is by default, held by one daemon at a
// time, and the epoch that numbers its runs.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace mrmp::server {

// Without --state-dir or state_dir in the config: $STATE_DIRECTORY (the first
// of its entries, as systemd's StateDirectory= gives it), else /var/lib/mrmp
// when running as root, else $XDG_STATE_HOME/mrmp, else ~/.local/state/mrmp.
// The same on every start, so that a restarted daemon reloads its roadmaps.
std::string default_state_dir();

// Another process holds the state dir.
class StateDirBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An exclusive lock (flock) on <dir>/lock for the life of the object; the
// file says which process and server id hold it. The lock goes with the
// process, however it ends. Throws StateDirBusy when another holds it.
class StateDirLock {
 public:
  StateDirLock(const std::string& dir, const std::string& server_id);
  ~StateDirLock();
  StateDirLock(const StateDirLock&) = delete;
  StateDirLock& operator=(const StateDirLock&) = delete;

 private:
  int fd_ = -1;
};

// Adds one to the epoch kept in <dir>/epoch (0 when there is none) and
// writes it durably (a new file, fsync, rename, fsync of the folder) before
// returning it, so that every run on one state dir has a higher epoch than
// the runs before it, even after a crash. Throws std::runtime_error when it
// cannot be written.
uint64_t next_epoch(const std::string& dir);

// Writes `data` to `path` durably and atomically: a temporary file in the
// same folder, fsync, rename over `path`, fsync of the folder.
void write_file_durably(const std::string& path, const std::string& data);

}  // namespace mrmp::server
