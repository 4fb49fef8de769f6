// `mrmp bench service`: request -> plan latency through a live mrmpd for a
// trivial 2-agent request, and, in the same run and with the same DDS
// profile, the bare DDS round trip (mrmp/ping -> mrmp/pong, echoed by the
// daemon's I/O thread). Prints both, and their difference: what planning and
// the service add on top of transport.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include "bench_commands.h"
#include "bench_stats.h"
#include "daemon_link.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp::cli {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

struct ServiceBenchArgs {
  std::string scenario = "examples/demo.yaml";
  int requests = 100;
  int pings = 1000;
  int warmup = 3;
  std::string csv;
  double server_timeout = 5.0;
};

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

int run_bench_service(const ServiceBenchArgs& a) {
  check_dds_environment();
  Scenario sc;
  io::WorkspaceBundle bundle;
  try {
    sc = io::load_scenario(a.scenario);
    bundle = io::read_bundle(a.scenario);
  } catch (const io::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  if (sc.agents.size() > 2) sc.agents.resize(2);
  client::TeamClient team;
  const milliseconds server_timeout(static_cast<long>(a.server_timeout * 1000));
  const milliseconds owner_timeout(static_cast<long>(kDefaultOwnerTimeout * 1000));
  if (int rc = ensure_workspace(team, bundle, server_timeout, owner_timeout); rc != kExitOk)
    return rc;

  // Bare DDS round trips, on the client's own participant.
  const dds::Participant& p = team.participant();
  dds::Topic<mrmp_msg_Ping> ping_topic(p, dds::ping_qos());
  dds::Topic<dds::PongTag> pong_topic(p, dds::ping_qos());
  dds::Writer<mrmp_msg_Ping> ping_writer(p, ping_topic, dds::ping_qos());
  dds::Entity pong_reader(dds::check(
      dds_create_reader(p.get(), pong_topic.get(), dds::ping_qos().get(), nullptr), "pong reader"));
  dds::ReadCondition pong_cond(pong_reader);
  dds::WaitSet ws(p);
  ws.attach(pong_cond, 1);
  const auto match_end = Clock::now() + server_timeout;
  while ((ping_writer.matched() == 0 || dds::subscription_matched(pong_reader.get()) == 0) &&
         Clock::now() < match_end) {
    std::this_thread::sleep_for(milliseconds(5));
  }
  mrmp_msg_Ping ping{};
  msg::set(ping.client_id, team.client_id(), "client_id");
  std::vector<double> rtt_ms;
  int lost = 0;
  for (int i = 0; i < a.pings + a.warmup; ++i) {
    ping.sequence_number = static_cast<uint64_t>(i + 1);
    ping.sent_ns = now_ns();
    ping_writer.write(ping);
    bool got = false;
    const auto end = Clock::now() + milliseconds(1000);
    while (!got && Clock::now() < end) {
      ws.wait(milliseconds(100));
      void* buf[8] = {nullptr};
      dds_sample_info_t info[8];
      const int n = dds_take(pong_reader.get(), buf, info, 8, 8);
      for (int k = 0; k < n; ++k) {
        const auto* m = static_cast<const mrmp_msg_Ping*>(buf[k]);
        if (info[k].valid_data && m->sequence_number == ping.sequence_number &&
            team.client_id() == m->client_id) {
          got = true;
          if (i >= a.warmup) rtt_ms.push_back(static_cast<double>(now_ns() - m->sent_ns) / 1e6);
        }
      }
      if (n > 0) dds_return_loan(pong_reader.get(), buf, n);
    }
    if (!got) ++lost;
  }

  // Request -> plan latency: a trivial 2-agent request, sequentially.
  msg::TeamRequest req = msg::team_request_for(sc);
  req.options.set("time_limit", 30);
  std::vector<double> latency_ms, planning_ms;
  int failed = 0;
  for (int i = 0; i < a.requests + a.warmup; ++i) {
    const auto t0 = Clock::now();
    const std::string id = team.submit(req, server_timeout);
    auto status = team.wait(id, milliseconds(60000));
    if (!status || status->state != mrmp_msg_STATE_SOLVED) {
      ++failed;
      continue;
    }
    auto plans = team.plans(*status, milliseconds(5000));
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (plans.size() != req.agents.size()) {
      ++failed;
      continue;
    }
    if (i >= a.warmup) {
      latency_ms.push_back(ms);
      planning_ms.push_back(plans.front().planning_time_s * 1000.0);
    }
  }

  struct Row {
    const char* name;
    const std::vector<double>* v;
  };
  const Row rows[] = {{"dds round trip (ping/pong)", &rtt_ms},
                      {"request -> plans (2 agents)", &latency_ms},
                      {"  of which planning (daemon)", &planning_ms}};
  std::printf("mrmp bench service: %d pings, %d requests (%d warm-up each), workspace %s\n",
              a.pings, a.requests, a.warmup, sc.workspace.name.c_str());
  std::printf("%-30s %8s %10s %10s %10s %10s\n", "metric", "n", "p50 [ms]", "p90 [ms]", "p99 [ms]",
              "max [ms]");
  for (const Row& r : rows) {
    std::printf("%-30s %8zu %10.3f %10.3f %10.3f %10.3f\n", r.name, r.v->size(),
                quantile(*r.v, 0.5), quantile(*r.v, 0.9), quantile(*r.v, 0.99),
                r.v->empty() ? 0.0 : *std::max_element(r.v->begin(), r.v->end()));
  }
  std::printf("difference of p50s (service - bare DDS): %.3f ms; of p99s: %.3f ms\n",
              quantile(latency_ms, 0.5) - quantile(rtt_ms, 0.5),
              quantile(latency_ms, 0.99) - quantile(rtt_ms, 0.99));
  std::printf("lost pings: %d   failed requests: %d\n", lost, failed);
  if (!a.csv.empty()) {
    std::ofstream out(a.csv);
    out << "metric,n,p50_ms,p90_ms,p99_ms,max_ms\n";
    for (const Row& r : rows) {
      out << r.name << "," << r.v->size() << "," << quantile(*r.v, 0.5) << ","
          << quantile(*r.v, 0.9) << "," << quantile(*r.v, 0.99) << ","
          << (r.v->empty() ? 0.0 : *std::max_element(r.v->begin(), r.v->end())) << "\n";
    }
  }
  return (failed == 0 && lost == 0) ? kExitOk : kExitNotSolved;
}

}  // namespace

void add_bench_service(CLI::App& bench, int* exit_code) {
  auto a = std::make_shared<ServiceBenchArgs>();
  auto* cmd = bench.add_subcommand(
      "service", "Request -> plan latency through a live mrmpd, against the bare DDS round trip");
  cmd->add_option("--scenario", a->scenario, "scenario whose workspace and first 2 agents are used")
      ->capture_default_str();
  cmd->add_option("--requests", a->requests, "timed requests")->capture_default_str();
  cmd->add_option("--pings", a->pings, "timed DDS round trips")->capture_default_str();
  cmd->add_option("--warmup", a->warmup, "untimed requests and pings first")->capture_default_str();
  cmd->add_option("--csv", a->csv, "write the table as CSV");
  cmd->add_option("--server-timeout", a->server_timeout, "seconds to wait for a daemon");
  cmd->callback([a, exit_code] { *exit_code = run_bench_service(*a); });
}

}  // namespace mrmp::cli
