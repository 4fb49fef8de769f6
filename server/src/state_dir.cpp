#include "state_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mrmp::server {

namespace fs = std::filesystem;

namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

void fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw std::runtime_error("cannot fsync " + path + ": " + std::strerror(err));
}

}  // namespace

std::string default_state_dir() {
  const std::string systemd = env("STATE_DIRECTORY");
  if (!systemd.empty()) return systemd.substr(0, systemd.find(':'));
  if (::geteuid() == 0) return "/var/lib/mrmp";
  const std::string xdg = env("XDG_STATE_HOME");
  if (!xdg.empty()) return (fs::path(xdg) / "mrmp").string();
  const std::string home = env("HOME");
  if (!home.empty()) return (fs::path(home) / ".local" / "state" / "mrmp").string();
  return (fs::temp_directory_path() / ("mrmp-" + std::to_string(::getuid()))).string();
}

StateDirLock::StateDirLock(const std::string& dir, const std::string& server_id) {
  fs::create_directories(dir);
  const std::string path = (fs::path(dir) / "lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::ifstream in(path);
    std::string holder;
    std::getline(in, holder);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      throw StateDirBusy("state dir " + dir + " is in use by another mrmpd (" +
                         (holder.empty() ? std::string("unknown process") : holder) +
                         "); give each daemon its own --state-dir");
    }
    throw std::runtime_error("cannot lock " + path + ": " + std::strerror(err));
  }
  const std::string who = "pid " + std::to_string(::getpid()) + ", server id " + server_id + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    ssize_t n = ::pwrite(fd_, who.data(), who.size(), 0);
    (void)n;  // the holder line is for the message above only
  }
}

StateDirLock::~StateDirLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

void write_file_durably(const std::string& path, const std::string& data) {
  const fs::path target(path);
  const fs::path temp = target.parent_path() /
                        ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + temp.string());
  }
  fsync_path(temp.string(), O_RDONLY);
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp);
    throw std::runtime_error("cannot rename " + temp.string() + ": " + ec.message());
  }
  fsync_path(target.parent_path().empty() ? "." : target.parent_path().string(),
             O_RDONLY | O_DIRECTORY);
}

uint64_t next_epoch(const std::string& dir) {
  const fs::path path = fs::path(dir) / "epoch";
  uint64_t epoch = 0;
  {
    std::ifstream in(path);
    std::string text;
    if (in && std::getline(in, text) && !text.empty()) {
      try {
        epoch = std::stoull(text);
      } catch (const std::exception&) {
        throw std::runtime_error(path.string() + " does not hold an epoch ('" + text.substr(0, 32) +
                                 "'); remove it only if no robot relies on earlier plans");
      }
    }
  }
  ++epoch;
  write_file_durably(path.string(), std::to_string(epoch) + "\n");
  return epoch;
}

}  // namespace mrmp::server
