#include "mrmp/io/file_access.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace mrmp::io {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// True if `p` (lexically normal) is `root` or below it, component by component.
bool under(const fs::path& p, const fs::path& root) {
  auto pi = p.begin();
  for (auto ri = root.begin(); ri != root.end(); ++ri, ++pi) {
    if (ri->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *ri) return false;
  }
  return true;
}

std::string strip_file_uri(const std::string& name) {
  std::string n = name;
  if (n.rfind("file://", 0) == 0) n = n.substr(7);
  if (n.find("://") != std::string::npos) {
    throw std::runtime_error("'" + name +
                             "' is a URI; only file paths (relative to the file naming them) "
                             "are supported");
  }
  if (n.empty()) throw std::runtime_error("an empty file name");
  if (n.find('\0') != std::string::npos) throw std::runtime_error("a file name with a NUL byte");
  return n;
}

std::string too_large(const std::string& what, size_t size, size_t limit) {
  return what + " is " + std::to_string(size) + " bytes, over the limit of " +
         std::to_string(limit);
}

// What a file that is not regular is, for the message that refuses it.
const char* file_type(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

// Closes a descriptor on every path out.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string read_regular_file(const std::string& path, size_t max_bytes) {
  if (path.empty()) throw std::runtime_error("file not found: (an empty path)");
  if (path.find('\0') != std::string::npos)
    throw std::runtime_error("file not found: a path with a NUL byte");
  // The type first, by stat (symbolic links followed), so that a device, a
  // FIFO or a directory is refused before it is even opened: opening a FIFO
  // blocks, and some devices act on open.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) throw std::runtime_error("file not found: " + path);
    throw std::runtime_error("cannot read " + path + ": " + std::strerror(err));
  }
  if (!S_ISREG(st.st_mode))
    throw std::runtime_error(path + " is " + file_type(st.st_mode) + ", not a regular file");
  if (static_cast<uint64_t>(st.st_size) > max_bytes)
    throw std::runtime_error(too_large("file " + path, static_cast<size_t>(st.st_size), max_bytes));
  // O_NONBLOCK: should the path have been swapped for a FIFO since the stat,
  // the open does not wait for a writer; the fstat below then refuses it.
  Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) {
    const int err = errno;
    if (err == ENOENT) throw std::runtime_error("file not found: " + path);
    throw std::runtime_error("cannot read " + path + ": " + std::strerror(err));
  }
  struct stat opened {};
  if (::fstat(fd.get(), &opened) != 0)
    throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  if (!S_ISREG(opened.st_mode))
    throw std::runtime_error(path + " is " + file_type(opened.st_mode) + ", not a regular file");
  // At most max_bytes + 1 bytes, whatever the size said: a file that grows
  // while it is read is still refused, never read without end.
  const size_t want =
      static_cast<size_t>(std::min<uint64_t>(static_cast<uint64_t>(opened.st_size), max_bytes) + 1);
  std::string data(want, '\0');
  size_t got = 0;
  while (got < data.size()) {
    const ssize_t n = ::read(fd.get(), data.data() + got, data.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    got += static_cast<size_t>(n);
    // The file grew since the fstat: read on, up to one byte past the cap.
    if (got == data.size() && data.size() <= max_bytes)
      data.resize(std::min(data.size() * 2, max_bytes + 1));
  }
  if (got > max_bytes)
    throw std::runtime_error(too_large("file " + path, got, max_bytes) + " (it grew while read)");
  data.resize(got);
  return data;
}

bool mesh_format_allowed(const std::string& path) {
  const std::string ext = lower(fs::path(path).extension().string());
  return ext == ".stl" || ext == ".obj" || ext == ".dae" || ext == ".ply";
}

FileAccess FileAccess::unconfined(const std::string& base_dir, FileLimits limits) {
  FileAccess a;
  a.mode_ = Mode::kUnconfined;
  a.base_ = fs::absolute(base_dir.empty() ? "." : base_dir).lexically_normal().string();
  a.limits_ = limits;
  return a;
}

FileAccess FileAccess::confined(const std::string& root, std::vector<std::string> extra_roots,
                                FileLimits limits) {
  FileAccess a;
  a.mode_ = Mode::kConfined;
  a.base_ = fs::absolute(root.empty() ? "." : root).lexically_normal().string();
  a.roots_.push_back(fs::weakly_canonical(a.base_).string());
  for (const std::string& r : extra_roots) a.roots_.push_back(fs::weakly_canonical(r).string());
  a.limits_ = limits;
  return a;
}

FileAccess FileAccess::bundle(std::map<std::string, std::string> files, FileLimits limits) {
  FileAccess a;
  a.mode_ = Mode::kBundle;
  std::map<std::string, std::string> normal;
  for (auto& [path, data] : files) {
    normal[fs::path(path).lexically_normal().generic_string()] = std::move(data);
  }
  a.files_ = std::make_shared<const std::map<std::string, std::string>>(std::move(normal));
  a.limits_ = limits;
  return a;
}

std::string FileAccess::resolve(const std::string& from, const std::string& name) const {
  const fs::path n(strip_file_uri(name));
  if (mode_ == Mode::kBundle) {
    if (n.is_absolute()) {
      throw std::runtime_error("'" + name +
                               "' is an absolute path; a workspace sent to the daemon may only "
                               "name files shipped with it, by relative paths");
    }
    const fs::path p = (fs::path(from).parent_path() / n).lexically_normal();
    if (p.empty() || *p.begin() == "..") {
      throw std::runtime_error("'" + name + "' climbs out of the workspace's files");
    }
    const std::string key = p.generic_string();
    if (!files_->count(key)) {
      throw std::runtime_error("'" + name + "' (" + key +
                               ") is not among the files shipped with "
                               "the workspace");
    }
    return key;
  }
  const fs::path dir = from.empty() ? fs::path(base_) : fs::path(from).parent_path();
  const fs::path p = (n.is_absolute() ? n : dir / n).lexically_normal();
  if (mode_ == Mode::kConfined) {
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(p, ec);
    const bool ok = !ec && std::any_of(roots_.begin(), roots_.end(), [&](const std::string& r) {
      return under(real, fs::path(r));
    });
    if (!ok) {
      throw std::runtime_error("'" + name + "' is outside the workspace file's folder " +
                               roots_.front() +
                               (roots_.size() > 1 ? " and the folders the daemon allows" : "") +
                               " (the daemon's config can allow more with allow_paths)");
    }
  }
  return p.string();
}

std::string FileAccess::read(const std::string& key) const {
  if (mode_ == Mode::kBundle) {
    auto it = files_->find(key);
    if (it == files_->end()) throw std::runtime_error("'" + key + "' is not shipped");
    if (it->second.size() > limits_.max_file_bytes)
      throw std::runtime_error(too_large("file " + key, it->second.size(), limits_.max_file_bytes));
    return it->second;
  }
  return read_regular_file(key, limits_.max_file_bytes);
}

}  // namespace mrmp::io
