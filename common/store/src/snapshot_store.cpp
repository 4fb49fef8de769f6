#include "mrmp/store/snapshot_store.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <exception>
#include <map>
#include <string_view>
#include <system_error>
#include <utility>

#include "crash_point_hook.h"
#include "mrmp/store/signature.h"

namespace fs = std::filesystem;

namespace mrmp::store {

namespace {

constexpr const char* kSuffix = ".roadmap";
constexpr const char* kPrevSuffix = ".roadmap.prev";
constexpr const char* kTempMarker = ".tmp.";

// A file descriptor, closed on destruction.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  bool ok() const { return fd_ >= 0; }
  // Closes now and reports close()'s error (0 if none): on some file systems a
  // write error surfaces only there.
  int close() {
    if (fd_ < 0) return 0;
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

int64_t now_unix_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string utc_stamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

std::string hex16(uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 0; i < 16; ++i) s[static_cast<size_t>(15 - i)] = digits[(v >> (4 * i)) & 0xF];
  return s;
}

std::string errno_text(int e) {
  return std::string(std::strerror(e)) + " (errno " + std::to_string(e) + ")";
}

bool exists_no_throw(const fs::path& p) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(p, ec));
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool write_all(int fd, std::string_view bytes, int* error_code) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      *error_code = errno;
      return false;
    }
    if (n == 0) {  // no progress and no error: treat as a full device
      *error_code = ENOSPC;
      return false;
    }
    done += static_cast<size_t>(n);
  }
  return true;
}

// Reads up to `size` bytes; fewer if the file shrank meanwhile.
bool read_all(int fd, uint64_t size, std::string* out, int* error_code) {
  out->assign(static_cast<size_t>(size), '\0');
  size_t done = 0;
  while (done < out->size()) {
    const ssize_t n = ::read(fd, out->data() + done, out->size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      *error_code = errno;
      return false;
    }
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  out->resize(done);
  return true;
}

std::string sanitize(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    out += ok ? c : '_';
    if (out.size() >= 48) break;
  }
  return out.empty() ? "_" : out;
}

}  // namespace

const char* to_string(LoadStatus s) {
  switch (s) {
    case LoadStatus::kLoaded:
      return "loaded";
    case LoadStatus::kMissing:
      return "missing";
    case LoadStatus::kQuarantined:
      return "quarantined";
    case LoadStatus::kDiscardedModelChanged:
      return "discarded_model_changed";
    case LoadStatus::kObstaclesChanged:
      return "obstacles_changed";
    case LoadStatus::kError:
      return "error";
  }
  return "unknown";
}

struct SnapshotStore::FileOutcome {
  LoadStatus status = LoadStatus::kMissing;
  std::optional<RoadmapSnapshot> snapshot;
  std::optional<Corruption> corruption;
  std::string message;
  bool usable() const { return snapshot.has_value(); }
};

SnapshotStore::SnapshotStore(fs::path dir, StoreOptions options)
    : dir_(std::move(dir)), options_(std::move(options)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_, ec))
    throw std::system_error(
        ec ? ec : std::make_error_code(std::errc::not_a_directory),
        "[mrmp::store::SnapshotStore] cannot use state directory '" + dir_.string() + "'");
  // Temporary files are hidden ('.' first) and carry ".tmp."; a writer that
  // crashed left them behind.
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(kTempMarker) != std::string::npos) {
      std::error_code rm;
      if (fs::remove(it->path(), rm))
        log().info("[mrmp::store] removed stale temporary file '{}'", it->path().string());
    }
  }
}

spdlog::logger& SnapshotStore::log() const {
  return options_.logger ? *options_.logger : *spdlog::default_logger_raw();
}

bool SnapshotStore::valid_key(const std::string& key) {
  if (key.empty() || key.size() > 200 || key[0] == '.') return false;
  return std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}

fs::path SnapshotStore::current_path(const std::string& key) const {
  return dir_ / (key + kSuffix);
}

fs::path SnapshotStore::previous_path(const std::string& key) const {
  return dir_ / (key + kPrevSuffix);
}

bool SnapshotStore::sync_dir(int* error_code) const {
  Fd fd(::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (!fd.ok() || ::fsync(fd.get()) != 0) {
    *error_code = errno;
    return false;
  }
  return true;
}

SaveResult SnapshotStore::fail(const std::string& key, int error_code, const std::string& what,
                               const fs::path& temp) {
  if (!temp.empty()) ::unlink(temp.c_str());
  SaveResult r;
  r.error_code = error_code;
  r.message = "saving roadmap '" + key + "' failed: " + what;
  log().error("[mrmp::store] {}; the previous snapshot is unchanged", r.message);
  return r;
}

std::optional<SaveResult> SnapshotStore::write_temp(const std::string& key, const fs::path& temp,
                                                    const std::string& bytes,
                                                    detail::CrashWrite write) {
  using detail::CrashStage;
  Fd fd(::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
  if (!fd.ok()) {
    const int e = errno;
    return fail(key, e, "cannot create '" + temp.string() + "': " + errno_text(e), {});
  }
  detail::crash_point(write, CrashStage::kOpened);
  int e = 0;
  // In two halves, so that the test hook can stop a write in the middle.
  const std::string_view all(bytes);
  const size_t half = all.size() / 2;
  if (!write_all(fd.get(), all.substr(0, half), &e))
    return fail(key, e, "writing '" + temp.string() + "': " + errno_text(e), temp);
  detail::crash_point(write, CrashStage::kHalfWritten);
  if (!write_all(fd.get(), all.substr(half), &e))
    return fail(key, e, "writing '" + temp.string() + "': " + errno_text(e), temp);
  detail::crash_point(write, CrashStage::kBeforeFsync);
  if (::fsync(fd.get()) != 0) {
    e = errno;
    return fail(key, e, "fsync of '" + temp.string() + "': " + errno_text(e), temp);
  }
  if ((e = fd.close()) != 0)
    return fail(key, e, "closing '" + temp.string() + "': " + errno_text(e), temp);
  return std::nullopt;
}

SaveResult SnapshotStore::save(const std::string& key, const RoadmapSnapshot& snapshot) try {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!valid_key(key)) return fail(key, EINVAL, "invalid key", {});

  RoadmapSnapshot stamped = snapshot;
  stamped.updated_unix_ms = now_unix_ms();
  if (stamped.created_unix_ms == 0) stamped.created_unix_ms = stamped.updated_unix_ms;
  std::string bytes, error;
  if (!encode_file(stamped, &bytes, &error)) return fail(key, EINVAL, error, {});
  // A file the loader would refuse is not worth writing.
  if (bytes.size() > options_.max_file_bytes)
    return fail(key, EFBIG,
                "snapshot of " + std::to_string(bytes.size()) + " bytes exceeds the cap of " +
                    std::to_string(options_.max_file_bytes),
                {});

  const std::string unique = std::to_string(::getpid()) + "." + std::to_string(++temp_counter_);
  const fs::path temp = dir_ / ("." + key + kSuffix + kTempMarker + unique);
  const fs::path current = current_path(key);
  const fs::path previous = previous_path(key);

  if (auto failed = write_temp(key, temp, bytes, detail::CrashWrite::kSnapshot)) return *failed;
  int e = 0;

  if (options_.keep_previous) {
    // Hard-link the current snapshot to `.prev` so that the current name never
    // goes missing; without hard links, rename it (load() then falls back to
    // `.prev` for the moment until the new one is renamed in).
    const fs::path link_temp = dir_ / ("." + key + kSuffix + kTempMarker + unique + ".prev");
    if (options_.link_previous && ::link(current.c_str(), link_temp.c_str()) == 0) {
      if (::rename(link_temp.c_str(), previous.c_str()) != 0) {
        e = errno;
        ::unlink(link_temp.c_str());
        log().warn("[mrmp::store] keeping '{}' as the previous snapshot failed: {}",
                   current.string(), errno_text(e));
      }
    } else if (!options_.link_previous || errno != ENOENT) {
      if (::rename(current.c_str(), previous.c_str()) != 0 && errno != ENOENT) {
        e = errno;
        log().warn("[mrmp::store] keeping '{}' as the previous snapshot failed: {}",
                   current.string(), errno_text(e));
      }
    }
  }
  detail::crash_point(detail::CrashWrite::kSnapshot, detail::CrashStage::kBeforeRename);
  if (::rename(temp.c_str(), current.c_str()) != 0) {
    e = errno;
    return fail(key, e,
                "renaming '" + temp.string() + "' to '" + current.string() + "': " + errno_text(e),
                temp);
  }
  detail::crash_point(detail::CrashWrite::kSnapshot, detail::CrashStage::kAfterRename);
  if (!sync_dir(&e)) {
    SaveResult r;
    r.error_code = e;
    r.message = "roadmap '" + key + "' was written but fsync of directory '" + dir_.string() +
                "' failed: " + errno_text(e);
    log().error("[mrmp::store] {}", r.message);
    return r;
  }
  SaveResult r;
  r.ok = true;
  r.bytes = bytes.size();
  log().debug("[mrmp::store] saved roadmap '{}': {} vertices, {} edges, {} bytes", key,
              stamped.vertices.size(), stamped.edges.size(), bytes.size());
  return r;
} catch (const std::exception& ex) {
  return fail(key, EIO, std::string("unexpected error: ") + ex.what(), {});
}

SaveResult SnapshotStore::save_file(const std::string& name, const std::string& bytes) try {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!valid_key(name)) return fail(name, EINVAL, "invalid file name", {});
  const std::string unique = std::to_string(::getpid()) + "." + std::to_string(++temp_counter_);
  const fs::path temp = dir_ / ("." + name + kTempMarker + unique);
  const fs::path target = dir_ / name;
  if (auto failed = write_temp(name, temp, bytes, detail::CrashWrite::kMemo)) return *failed;
  int e = 0;
  detail::crash_point(detail::CrashWrite::kMemo, detail::CrashStage::kBeforeRename);
  if (::rename(temp.c_str(), target.c_str()) != 0) {
    e = errno;
    return fail(name, e, "renaming '" + temp.string() + "': " + errno_text(e), temp);
  }
  detail::crash_point(detail::CrashWrite::kMemo, detail::CrashStage::kAfterRename);
  SaveResult r;
  if (!sync_dir(&e)) {
    r.error_code = e;
    r.message = "'" + name + "' was written but fsync of the directory failed: " + errno_text(e);
    log().error("[mrmp::store] {}", r.message);
    return r;
  }
  r.ok = true;
  r.bytes = bytes.size();
  return r;
} catch (const std::exception& ex) {
  return fail(name, EIO, std::string("unexpected error: ") + ex.what(), {});
}

std::optional<std::string> SnapshotStore::read_file(const std::string& name,
                                                    std::string* error) const {
  std::lock_guard<std::mutex> lock(mutex_);
  error->clear();
  if (!valid_key(name)) {
    *error = "invalid file name";
    return std::nullopt;
  }
  const fs::path path = dir_ / name;
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (!fd.ok()) {
    if (errno != ENOENT) *error = "cannot open '" + path.string() + "': " + errno_text(errno);
    return std::nullopt;
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    *error = "cannot stat '" + path.string() + "': " + errno_text(errno);
    return std::nullopt;
  }
  // One byte over the cap is enough for the decoder to refuse the file.
  const uint64_t size =
      std::min<uint64_t>(static_cast<uint64_t>(st.st_size), options_.max_file_bytes + 1);
  std::string bytes;
  int e = 0;
  if (!read_all(fd.get(), size, &bytes, &e)) {
    *error = "reading '" + path.string() + "': " + errno_text(e);
    return std::nullopt;
  }
  return bytes;
}

std::string SnapshotStore::quarantine_file(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!valid_key(name)) return {};
  return quarantine(dir_ / name);
}

std::string SnapshotStore::quarantine(const fs::path& path) {
  fs::path target = path.string() + ".corrupt";
  if (exists_no_throw(target)) {
    const std::string stamped = path.string() + ".corrupt." + utc_stamp();
    target = stamped;
    for (int i = 1; exists_no_throw(target); ++i) target = stamped + "-" + std::to_string(i);
  }
  if (::rename(path.c_str(), target.c_str()) != 0) {
    const int e = errno;
    log().error("[mrmp::store] cannot rename '{}' aside: {}", path.string(), errno_text(e));
    return {};
  }
  int e = 0;
  if (!sync_dir(&e))
    log().warn("[mrmp::store] fsync of '{}' failed: {}", dir_.string(), errno_text(e));
  return target.string();
}

SnapshotStore::FileOutcome SnapshotStore::load_file(const fs::path& path,
                                                    const Signatures& expected) {
  FileOutcome out;
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (!fd.ok()) {
    const int e = errno;
    if (e == ENOENT) {
      out.status = LoadStatus::kMissing;
      out.message = "'" + path.string() + "' does not exist";
    } else {
      out.status = LoadStatus::kError;
      out.message = "cannot open '" + path.string() + "': " + errno_text(e);
    }
    return out;
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode)) {
    out.status = LoadStatus::kError;
    out.message = "'" + path.string() + "' is not a readable regular file";
    return out;
  }
  DecodeResult decoded;
  const auto size = static_cast<uint64_t>(st.st_size);
  if (size > options_.max_file_bytes) {
    // Refused before reading a byte of it.
    decoded.corruption = Corruption::kOversize;
    decoded.message = "file of " + std::to_string(size) + " bytes exceeds the cap of " +
                      std::to_string(options_.max_file_bytes);
  } else {
    std::string bytes;
    int e = 0;
    if (!read_all(fd.get(), size, &bytes, &e)) {
      out.status = LoadStatus::kError;
      out.message = "reading '" + path.string() + "': " + errno_text(e);
      return out;
    }
    decoded = decode_file(bytes, options_.max_file_bytes);
  }
  fd.close();

  if (decoded.corruption) {
    const std::string aside = quarantine(path);
    out.status = LoadStatus::kQuarantined;
    out.corruption = decoded.corruption;
    out.message = "'" + path.string() + "' is damaged (" + to_string(*decoded.corruption) +
                  "): " + decoded.message +
                  (aside.empty() ? "; could not rename it aside" : "; renamed to '" + aside + "'");
    return out;
  }
  RoadmapSnapshot& s = *decoded.snapshot;
  if (s.signatures.model != expected.model) {
    out.status = LoadStatus::kDiscardedModelChanged;
    out.message = "'" + path.string() +
                  "' was built for another robot model, mounting or time step (model signature " +
                  hex16(s.signatures.model) + ", expected " + hex16(expected.model) + ")";
    return out;
  }
  if (s.signatures.obstacles != expected.obstacles) {
    const uint64_t stored = s.signatures.obstacles;
    mark_unknown(&s);
    // Unknown now means "not yet checked against the expected workspace".
    s.signatures.obstacles = expected.obstacles;
    out.status = LoadStatus::kObstaclesChanged;
    out.message = "'" + path.string() +
                  "': workspace bounds or obstacles changed (obstacles signature " + hex16(stored) +
                  " stored, " + hex16(expected.obstacles) + " expected); " +
                  std::to_string(s.vertices.size()) + " vertices and " +
                  std::to_string(s.edges.size()) + " edges kept for revalidation";
  } else {
    out.status = LoadStatus::kLoaded;
    out.message = "'" + path.string() + "': " + std::to_string(s.vertices.size()) + " vertices, " +
                  std::to_string(s.edges.size()) + " edges";
  }
  out.snapshot = std::move(decoded.snapshot);
  return out;
}

LoadResult SnapshotStore::load(const std::string& key, const Signatures& expected) {
  LoadResult result;
  try {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!valid_key(key)) {
      result.status = LoadStatus::kError;
      result.message = "invalid roadmap key '" + key + "'";
      log().error("[mrmp::store] {}", result.message);
      return result;
    }
    FileOutcome current = load_file(current_path(key), expected);
    FileOutcome chosen;
    bool from_previous = false;
    std::string note;
    if (current.usable()) {
      chosen = std::move(current);
    } else {
      FileOutcome previous;
      if (options_.keep_previous) previous = load_file(previous_path(key), expected);
      if (previous.usable()) {
        from_previous = true;
        note = current.status == LoadStatus::kMissing
                   ? ""
                   : " (the current snapshot was not used: " + current.message + ")";
        chosen = std::move(previous);
      } else if (current.status == LoadStatus::kMissing) {
        chosen = std::move(previous);  // missing too, or why the previous one failed
        if (chosen.status != LoadStatus::kMissing) from_previous = true;
      } else {
        if (previous.status != LoadStatus::kMissing)
          note = "; the previous snapshot was not used either: " + previous.message;
        chosen = std::move(current);
      }
    }
    result.status = chosen.status;
    result.snapshot = std::move(chosen.snapshot);
    result.corruption = chosen.corruption;
    result.from_previous = from_previous;
    result.message = "roadmap '" + key + "' " + to_string(chosen.status) +
                     (from_previous ? " from the previous snapshot" : "") + ": " + chosen.message +
                     note;
  } catch (const std::exception& e) {
    result = LoadResult();
    result.status = LoadStatus::kError;
    result.message = "roadmap '" + key + "': unexpected error: " + e.what();
  }
  switch (result.status) {
    case LoadStatus::kLoaded:
      if (result.from_previous)
        log().warn("[mrmp::store] {}", result.message);
      else
        log().info("[mrmp::store] {}", result.message);
      break;
    case LoadStatus::kMissing:
      log().debug("[mrmp::store] {}", result.message);
      break;
    case LoadStatus::kObstaclesChanged:
      log().warn("[mrmp::store] {}", result.message);
      break;
    case LoadStatus::kDiscardedModelChanged:
      log().warn("[mrmp::store] {}; rebuilding", result.message);
      break;
    case LoadStatus::kQuarantined:
    case LoadStatus::kError:
      log().error("[mrmp::store] {}; rebuilding", result.message);
      break;
  }
  return result;
}

std::vector<StoredRoadmapInfo> SnapshotStore::list() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, bool> keys;  // key -> has a current snapshot
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    if (ends_with(name, kSuffix)) {
      keys[name.substr(0, name.size() - std::strlen(kSuffix))] = true;
    } else if (ends_with(name, kPrevSuffix)) {
      keys.emplace(name.substr(0, name.size() - std::strlen(kPrevSuffix)), false);
    }
  }
  std::vector<StoredRoadmapInfo> out;
  for (const auto& [key, has_current] : keys) {
    if (!valid_key(key)) continue;
    StoredRoadmapInfo info;
    info.key = key;
    info.has_previous = exists_no_throw(previous_path(key));
    info.from_previous = !has_current;
    const fs::path path = has_current ? current_path(key) : previous_path(key);
    Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    struct stat st {};
    if (!fd.ok() || ::fstat(fd.get(), &st) != 0) {
      info.error = "cannot open: " + errno_text(errno);
      out.push_back(std::move(info));
      continue;
    }
    info.file_bytes = static_cast<uint64_t>(st.st_size);
    info.mtime_unix_ms = static_cast<int64_t>(st.st_mtim.tv_sec) * 1000 +
                         static_cast<int64_t>(st.st_mtim.tv_nsec / 1000000);
    if (info.file_bytes > options_.max_file_bytes) {
      info.error = "file exceeds the cap of " + std::to_string(options_.max_file_bytes) + " bytes";
      out.push_back(std::move(info));
      continue;
    }
    std::string bytes;
    int e = 0;
    if (!read_all(fd.get(), info.file_bytes, &bytes, &e)) {
      info.error = "read error: " + errno_text(e);
      out.push_back(std::move(info));
      continue;
    }
    const DecodeResult decoded = decode_file(bytes, options_.max_file_bytes);
    if (!decoded.snapshot) {
      info.error = std::string(to_string(*decoded.corruption)) + ": " + decoded.message;
    } else {
      const RoadmapSnapshot& s = *decoded.snapshot;
      info.owner = s.owner;
      info.vertices = static_cast<int>(s.vertices.size());
      info.edges = static_cast<long>(s.edges.size());
      info.components = count_components(s);
    }
    out.push_back(std::move(info));
  }
  return out;
}

std::string key_for(const RoadmapOwner& owner) {
  SignatureHasher h;
  h.str("mrmp.owner/1");
  h.str(owner.workspace);
  h.str(owner.model);
  h.pose(owner.mounting);
  h.str(owner.agent_id);
  std::string key = sanitize(owner.workspace) + "." + sanitize(owner.model);
  if (!owner.agent_id.empty()) key += "." + sanitize(owner.agent_id);
  return key + "." + hex16(h.value());
}

}  // namespace mrmp::store
