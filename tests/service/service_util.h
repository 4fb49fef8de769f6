// Shared by the service tests: child processes and a fixture that gives each
// test its own DDS domain, discovery tag and directory.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "../common/plan_compare.h"
#include "mrmp/client/clients.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/io/plan_json.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp::test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

inline std::string example(const std::string& name) {
  return std::string(MRMP_SOURCE_DIR) + "/examples/" + name;
}

// A child process with its output in a log file; killed if still running
// when it goes out of scope.
class Process {
 public:
  // fsize_limit > 0: the child runs under RLIMIT_FSIZE (a full disk). `env`
  // ("NAME=value") is added to this process's environment for the child.
  Process(const std::vector<std::string>& argv, const std::string& log, long fsize_limit = 0,
          const std::vector<std::string>& env = {})
      : log_(log) {
    // Built before fork: the child only makes system calls.
    std::vector<std::string> environment(env);
    for (char** e = environ; *e; ++e) {
      const std::string entry = *e;
      const std::string name = entry.substr(0, entry.find('=') + 1);
      if (std::none_of(env.begin(), env.end(),
                       [&](const std::string& x) { return x.rfind(name, 0) == 0; }))
        environment.push_back(entry);
    }
    std::vector<char*> envp;
    for (std::string& e : environment) envp.push_back(e.data());
    envp.push_back(nullptr);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_ = fork();
    if (pid_ == 0) {
      if (fsize_limit > 0) {
        struct rlimit rl;
        rl.rlim_cur = rl.rlim_max = static_cast<rlim_t>(fsize_limit);
        setrlimit(RLIMIT_FSIZE, &rl);
      }
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
      }
      execve(args[0], args.data(), envp.data());
      _exit(127);
    }
  }
  ~Process() {
    if (pid_ > 0 && running()) {
      kill(pid_, SIGKILL);
      wait_for(5s);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool running() {
    if (exited_) return false;
    int st = 0;
    const pid_t r = waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      exited_ = true;
      status_ = st;
      return false;
    }
    return true;
  }
  // Exit code, or -1 if still running after `timeout`, or 128+signal.
  int wait_for(std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (running()) {
      if (Clock::now() > end) return -1;
      std::this_thread::sleep_for(10ms);
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  }
  void signal(int sig) const { kill(pid_, sig); }
  std::string log() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
  std::string log_;
};

class Service : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    name_ = std::string(info->test_suite_name()) + "." + info->name();
    uint64_t h = 1469598103934665603ULL;
    for (unsigned char c : name_) h = (h ^ c) * 1099511628211ULL;
    const int domain = 20 + static_cast<int>(h % 200);
    const std::string uri =
        std::string("file://") + MRMP_SOURCE_DIR + "/deploy/cyclonedds-loopback.xml";
    setenv("CYCLONEDDS_URI", uri.c_str(), 1);
    setenv("MRMP_DDS_DOMAIN", std::to_string(domain).c_str(), 1);
    std::string tag = name_;
    for (char& c : tag) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    setenv("MRMP_DDS_TAG", tag.c_str(), 1);
    dir_ = fs::path(MRMP_BINARY_DIR) / "service-tests" / tag;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // `env`: "NAME=value" entries for the daemon's environment (test hooks).
  std::unique_ptr<Process> start_daemon(std::vector<std::string> extra = {}, bool with_demo = true,
                                        long fsize_limit = 0,
                                        const std::vector<std::string>& env = {}) {
    std::vector<std::string> argv = {MRMPD,         "--state-dir", (dir_ / "state").string(),
                                     "--server-id", "mrmpd-test",  "--log-level",
                                     "debug"};
    if (with_demo) {
      for (const char* w : {"demo.yaml", "crossing-8.yaml", "crossing-16.yaml"}) {
        argv.push_back("--workspace");
        argv.push_back(example(w));
      }
    }
    for (auto& e : extra) argv.push_back(e);
    auto p = std::make_unique<Process>(
        argv, (dir_ / ("mrmpd-" + std::to_string(++daemons_) + ".log")).string(), fsize_limit, env);
    return p;
  }

  // Runs the mrmp CLI to completion; returns its exit code, output in *out.
  int cli(const std::vector<std::string>& args, std::string* out = nullptr,
          std::chrono::milliseconds timeout = 120s) {
    std::vector<std::string> argv = {MRMP};
    for (const auto& a : args) argv.push_back(a);
    Process p(argv, (dir_ / ("cli-" + std::to_string(++clis_) + ".log")).string());
    const int rc = p.wait_for(timeout);
    if (out) *out = p.log();
    return rc;
  }

  std::unique_ptr<Process> cli_async(const std::vector<std::string>& args, const std::string& log) {
    std::vector<std::string> argv = {MRMP};
    for (const auto& a : args) argv.push_back(a);
    return std::make_unique<Process>(argv, (dir_ / log).string());
  }

  // Follows `id` until a status satisfies `pred` (true), it is final without
  // doing so, or `timeout` passes (false). Returns as soon as one does, so a
  // generous timeout costs nothing on a fast machine.
  static bool wait_for_status(client::TeamClient& team, const std::string& id,
                              const std::function<bool(const msg::RequestStatus&)>& pred,
                              std::chrono::milliseconds timeout) {
    bool seen = false;
    const auto end = Clock::now() + timeout;
    while (!seen && Clock::now() < end) {
      auto status =
          team.wait(id, 100ms, [&](const msg::RequestStatus& s) { seen = seen || pred(s); });
      if (status) return seen;  // final
    }
    return seen;
  }
  // The same until the status is `state`.
  static bool wait_for_state(client::TeamClient& team, const std::string& id,
                             mrmp_msg_RequestState state, std::chrono::milliseconds timeout) {
    return wait_for_status(
        team, id, [&](const msg::RequestStatus& s) { return s.state == state; }, timeout);
  }

  static msg::TeamRequest request_from(const Scenario& sc, double time_limit = 60.0) {
    msg::TeamRequest r = msg::team_request_for(sc);
    r.options.set("time_limit", time_limit);
    return r;
  }

  // The daemon's answer to `request` is solved, validates, and is `local`
  // (in-process planning of the same request): the same cost and paths.
  static void expect_answer_is(client::TeamClient& team, Process& daemon,
                               const msg::TeamRequest& request, const Scenario& sc,
                               const Plan& local) {
    auto status = team.wait(team.submit(request), 90s);
    ASSERT_TRUE(status) << daemon.log();
    ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED)
        << status->error_code << ": " << status->message;
    Plan plan = msg::assemble_plan(team.plans(*status, 10s));
    expect_valid(sc, plan);
    expect_same_plan(local, plan);
  }

  // The plan passes the independent validator (obstacles, every pair of
  // robots, bounds and velocity limits at a tenth of the time step).
  static void expect_valid(const Scenario& sc, const Plan& plan) {
    ASSERT_EQ(plan.status, Status::kSolved);
    ASSERT_EQ(plan.agents.size(), sc.agents.size());
    const ValidationReport report = validate_plan(sc, plan);
    EXPECT_FALSE(report.violation.has_value()) << report.violation->message;
    EXPECT_GT(report.samples, 0);
    EXPECT_LE(plan.lower_bound, plan.cost + 1e-9);
  }

  std::string name_;
  fs::path dir_;
  int daemons_ = 0, clis_ = 0;
  static constexpr const char* MRMPD = MRMPD_PATH;
  static constexpr const char* MRMP = MRMP_PATH;
};

}  // namespace mrmp::test
