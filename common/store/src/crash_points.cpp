#include "mrmp/store/crash_points.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <mutex>

#include "crash_point_hook.h"

namespace mrmp::store {

namespace {

constexpr int kStages = 5;

struct Hook {
  std::mutex mutex;
  int point = -1;  // index into crash_points(); -1: disarmed
  long nth = 0;
  long hits = 0;
};

Hook& hook() {
  static Hook h;
  return h;
}

std::atomic<bool> g_armed{false};
std::once_flag g_env_once;

void write_stderr(const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(2, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<size_t>(n);
  }
}

bool arm(const std::string& spec, std::string* error) {
  Hook& h = hook();
  std::lock_guard<std::mutex> lock(h.mutex);
  h.point = -1;
  h.nth = 0;
  h.hits = 0;
  g_armed.store(false);
  if (spec.empty()) return true;
  const size_t colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  long nth = 1;
  if (colon != std::string::npos) {
    const std::string count = spec.substr(colon + 1);
    char* end = nullptr;
    errno = 0;
    nth = std::strtol(count.c_str(), &end, 10);
    if (count.empty() || *end != '\0' || errno != 0 || nth < 1) {
      if (error) *error = "'" + count + "' is not a positive count";
      return false;
    }
  }
  const std::vector<std::string>& points = test_hooks::crash_points();
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i] != name) continue;
    h.point = static_cast<int>(i);
    h.nth = nth;
    g_armed.store(true);
    return true;
  }
  if (error) *error = "no crash point is named '" + name + "'";
  return false;
}

void read_env_once() {
  std::call_once(g_env_once, [] {
    const char* env = std::getenv(test_hooks::kCrashPointEnv);
    if (!env || !*env) return;
    std::string error;
    if (!arm(env, &error))
      write_stderr(std::string("mrmp_store: ignoring ") + test_hooks::kCrashPointEnv + "='" + env +
                   "': " + error + "\n");
  });
}

}  // namespace

namespace test_hooks {

const std::vector<std::string>& crash_points() {
  static const std::vector<std::string> points = [] {
    std::vector<std::string> out;
    for (const char* write : {"snapshot", "memo"}) {
      for (const char* stage :
           {"opened", "half_written", "before_fsync", "before_rename", "after_rename"})
        out.push_back(std::string(write) + "." + stage);
    }
    return out;
  }();
  return points;
}

bool arm_crash_point(const std::string& spec, std::string* error) {
  read_env_once();  // so that the environment does not override this later
  return arm(spec, error);
}

}  // namespace test_hooks

namespace detail {

void crash_point(CrashWrite write, CrashStage stage) {
  read_env_once();
  if (!g_armed.load(std::memory_order_relaxed)) return;
  const int point = static_cast<int>(write) * kStages + static_cast<int>(stage);
  Hook& h = hook();
  long hit = 0;
  {
    std::lock_guard<std::mutex> lock(h.mutex);
    if (h.point != point || ++h.hits != h.nth) return;
    hit = h.hits;
  }
  write_stderr(std::string(test_hooks::kCrashMarker) + test_hooks::crash_points()[point] +
               " reached (hit " + std::to_string(hit) + "); raising SIGKILL\n");
  ::kill(::getpid(), SIGKILL);
  for (;;) ::pause();  // SIGKILL cannot be caught; this is not reached
}

}  // namespace detail

}  // namespace mrmp::store
