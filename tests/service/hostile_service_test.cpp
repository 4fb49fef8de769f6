// Issue 32: the hostile-input suite (tests/hostile/cases.tsv) through a live
// mrmpd over loopback DDS. Every scenario case that applies to the daemon
// (its `daemon` column is not `-`) is published raw as a workspace sample:
// the document as it is (renamed to a workspace of its own) with the files
// it names, read from tests/hostile/files. When the daemon takes the
// workspace, the case's agents, read raw from the YAML (no checks: NaN,
// 1e300 and wrong sizes go out as they are), go out as a team request with
// the document's own time_limit and seed. Then:
//
//   ws   the workspace sample is refused (a failed status with a code);
//   x    the workspace is refused, or the request ends without a plan (a
//        failed, infeasible or timeout status with a code or a message);
//   ok   the workspace is taken and the request is solved with a valid plan;
//   any  the daemon answers (a solved plan must validate).
//
// After every case the daemon must still be alive; after every class it
// still solves a good request. One test per class, one daemon each.
#include <yaml-cpp/yaml.h>

#include <regex>

#include "mrmp/io/workspace_bundle.h"
#include "service_util.h"

namespace mrmp::test {
namespace {

struct HostileCase {
  std::string id, cls, cmd, args, exit, daemon;
};

const fs::path kHostile = fs::path(MRMP_SOURCE_DIR) / "tests" / "hostile";

std::vector<HostileCase> manifest() {
  std::vector<HostileCase> out;
  std::ifstream in(kHostile / "cases.tsv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string x;
    while (std::getline(s, x, '\t')) f.push_back(x);
    if (f.size() < 7) continue;
    out.push_back({f[0], f[1], f[2], f[3], f[4], f[6]});
  }
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool is_identifier(const std::string& s) {
  static const std::regex re("[A-Za-z0-9_-][A-Za-z0-9._-]{0,63}");
  return std::regex_match(s, re);
}

// The document's files as `mrmp workspace apply` would ship them: every file
// it names under `file:` and `urdf:`, and every mesh a shipped URDF names,
// when it is a regular file inside the document's folder. Names the daemon
// must refuse (absolute, climbing, missing, devices) are simply not shipped.
std::vector<io::BundleFile> shipped_files(const std::string& document, const fs::path& dir) {
  std::vector<io::BundleFile> out;
  std::set<std::string> seen;
  auto ship = [&](const std::string& rel) {
    if (!io::safe_relative_path(rel) || seen.count(rel)) return false;
    const fs::path p = dir / rel;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec) || fs::file_size(p, ec) > (8u << 20)) return false;
    seen.insert(rel);
    out.push_back(io::BundleFile{rel, slurp(p)});
    return true;
  };
  std::vector<std::string> names;
  try {
    names = io::referenced_files(document);
  } catch (...) {
  }
  for (const std::string& n : names) {
    if (!ship(n)) continue;
    if (fs::path(n).extension() != ".urdf") continue;
    const std::string urdf = out.back().data;
    static const std::regex mesh("filename=\"([^\"]+)\"");
    for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), mesh);
         it != std::sregex_iterator(); ++it) {
      std::string m = (*it)[1];
      if (m.rfind("file://", 0) == 0) m = m.substr(7);
      ship((fs::path(n).parent_path() / m).lexically_normal().string());
    }
  }
  return out;
}

// Numbers as the YAML spells them, with no checks: a word becomes NaN.
double raw_number(const YAML::Node& n) {
  try {
    return n.as<double>();
  } catch (...) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

Config raw_config(const YAML::Node& n) {
  std::vector<double> v;
  if (n && n.IsSequence()) {
    for (size_t i = 0; i < n.size() && i < 64; ++i) v.push_back(raw_number(n[i]));
  }
  Config c(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) c[static_cast<Eigen::Index>(i)] = v[i];
  return c;
}

Vec3 raw_vec3(const YAML::Node& n) {
  Vec3 v = Vec3::Zero();
  if (n && n.IsSequence()) {
    for (size_t i = 0; i < 3 && i < n.size(); ++i)
      v[static_cast<Eigen::Index>(i)] = raw_number(n[i]);
  }
  return v;
}

// The case's agents and options as a request, or nullopt when the document
// has no list of agents to send.
std::optional<msg::TeamRequest> raw_request(const std::string& document,
                                            const std::string& workspace) {
  YAML::Node root;
  try {
    root = YAML::Load(document);
    if (!root.IsMap() || !root["agents"] || !root["agents"].IsSequence() ||
        root["agents"].size() == 0)
      return std::nullopt;
    msg::TeamRequest r;
    r.workspace = workspace;
    for (const YAML::Node& a : root["agents"]) {
      if (!a.IsMap()) continue;
      msg::AgentSpec s;
      s.id = a["id"] && a["id"].IsScalar() ? a["id"].Scalar() : "";
      s.model = a["model"] && a["model"].IsScalar() ? a["model"].Scalar() : "";
      s.start = raw_config(a["start"]);
      s.goal = raw_config(a["goal"]);
      if (a["base"] && a["base"].IsMap()) {
        Pose p;
        p.xyz = raw_vec3(a["base"]["xyz"]);
        p.rpy = raw_vec3(a["base"]["rpy"]);
        s.base = p;
      }
      r.agents.push_back(std::move(s));
    }
    r.options.set("time_limit", 5.0);
    const YAML::Node planner = root["planner"];
    if (planner && planner.IsMap()) {
      if (planner["time_limit"]) r.options.set("time_limit", raw_number(planner["time_limit"]));
      if (planner["seed"]) {
        try {
          r.options.set("seed", planner["seed"].as<uint64_t>());
        } catch (...) {
        }
      }
    }
    return r;
  } catch (...) {
    return std::nullopt;
  }
}

class HostileService : public Service, public ::testing::WithParamInterface<std::string> {};

TEST_P(HostileService, CasesAreRefusedAndTheDaemonKeepsServing) {
  const std::string cls = GetParam();
  std::vector<HostileCase> cases;
  for (const HostileCase& c : manifest()) {
    if (c.cls != cls || c.daemon == "-" || c.cmd.rfind("plan", 0) != 0) continue;
    const std::string first = c.args.substr(0, c.args.find(' '));
    if (first.empty() || first[0] == '@' || first[0] == '/') continue;
    cases.push_back(c);
  }
  if (cases.empty()) GTEST_SKIP() << "no daemon case in class " << cls;

  auto daemon = start_daemon();
  auto team = std::make_unique<client::TeamClient>();
  ASSERT_TRUE(team->wait_for_server(10s)) << daemon->log();
  std::ofstream table(dir_ / "results.tsv");
  int failures = 0;

  for (const HostileCase& c : cases) {
    SCOPED_TRACE("case " + c.id);
    const fs::path file = kHostile / "files" / c.args.substr(0, c.args.find(' '));
    std::string document = slurp(file);
    // A workspace of its own per case, unless its name is the hostile part.
    std::string name = "h-" + c.id.substr(0, 60);
    static const std::regex name_re("(workspace:[ \\t]*\\r?\\n[ \\t]+name:[ \\t]*)([^\\r\\n]*)");
    std::smatch m;
    if (std::regex_search(document, m, name_re)) {
      std::string given = m[2];
      if (given.size() >= 2 && given.front() == '"' && given.back() == '"')
        given = given.substr(1, given.size() - 2);
      if (is_identifier(given)) {
        document = std::regex_replace(document, name_re, "$1" + name,
                                      std::regex_constants::format_first_only);
      } else {
        name = given;  // the sample's key must equal workspace.name
      }
    }
    msg::WorkspaceSpec spec;
    spec.workspace = name;
    spec.document = document;
    std::vector<io::BundleFile> files = shipped_files(document, file.parent_path());
    for (const auto& f : files) spec.files.push_back(msg::WorkspaceFile{f.path, f.data});
    spec.revision = io::bundle_revision(spec.document, files);

    std::string outcome, detail;
    bool solved = false;
    std::optional<msg::RequestStatus> final_status;
    try {
      std::optional<std::string> refused = team->apply_workspace(spec, 20s);
      if (refused) {
        outcome = "ws-refused";
        detail = *refused;
      } else if (auto request = raw_request(document, name)) {
        const std::string* tl_text = request->options.find("time_limit");
        const double tl = tl_text ? std::strtod(tl_text->c_str(), nullptr) : 0.0;
        const auto wait = std::chrono::milliseconds(
            std::isfinite(tl) && tl > 0 && tl <= 60 ? static_cast<long>((tl + 15) * 1000) : 20000L);
        std::string id;
        try {
          id = team->submit(*request);
        } catch (const std::length_error& e) {
          outcome = "not-sendable";  // the wire's bounds, before any sample
          detail = e.what();
        }
        if (!id.empty()) {
          final_status = team->wait(id, wait);
          if (!final_status) {
            outcome = "no-answer";
          } else if (final_status->state == mrmp_msg_STATE_SOLVED) {
            outcome = "solved";
            solved = true;
          } else {
            outcome = std::string("req-") + msg::to_string(final_status->state);
            detail = final_status->error_code + ": " + final_status->message;
          }
        }
      } else {
        outcome = "ws-accepted-no-agents";
      }
    } catch (const std::length_error& e) {
      outcome = "not-sendable";
      detail = e.what();
    }

    bool ok = true;
    std::string why;
    const bool refused = outcome == "ws-refused" || outcome == "not-sendable";
    const bool failed = refused || outcome.rfind("req-", 0) == 0;
    if (outcome == "no-answer") {
      ok = false;
      why = "no final status";
    } else if (c.daemon == "ws") {
      ok = refused;
      why = "the workspace sample should have been refused";
    } else if (c.daemon == "x") {
      ok = failed && !detail.empty();
      why = "the daemon should have refused the input with a code";
    } else if (c.daemon == "ok") {
      ok = solved;
      why = "a good input should have been solved";
    }
    if (ok && solved) {
      // A plan the daemon published must pass the validator, against the
      // document as the daemon read it.
      try {
        std::map<std::string, std::string> shipped;
        for (const auto& f : files) shipped[f.path] = f.data;
        Scenario sc =
            io::parse_scenario(document, "mrmp/workspace:" + name, io::FileAccess::bundle(shipped));
        const Plan plan = msg::assemble_plan(team->plans(*final_status, 10s));
        const ValidationReport report = validate_plan(sc, plan);
        if (report.violation) {
          ok = false;
          why = "the daemon's plan fails validation: " + report.violation->message;
        }
      } catch (const std::exception& e) {
        if (c.daemon == "ok") {
          ok = false;
          why = std::string("the daemon solved what the loader refuses: ") + e.what();
        }
      }
    }
    const bool alive = daemon->running();
    if (!alive) {
      ok = false;
      why = "the daemon died";
    }
    table << c.id << "\t" << c.daemon << "\t" << outcome << "\t" << (ok ? "PASS" : "FAIL") << "\t"
          << detail.substr(0, 200) << "\n";
    std::printf("[hostile] %-28s %-4s %-22s %s %s\n", c.id.c_str(), c.daemon.c_str(),
                outcome.c_str(), ok ? "PASS" : "FAIL", detail.substr(0, 120).c_str());
    if (!ok) {
      ++failures;
      ADD_FAILURE() << c.id << ": " << why << " (got " << outcome << ": " << detail << ")";
    }
    if (!alive) {
      // Keep going with a fresh daemon, so that one crash does not hide the rest.
      ADD_FAILURE() << "mrmpd died on " << c.id << ":\n" << daemon->log().substr(0, 4000);
      team.reset();
      daemon = start_daemon();
      team = std::make_unique<client::TeamClient>();
      ASSERT_TRUE(team->wait_for_server(10s)) << daemon->log();
    }
  }
  std::printf("[hostile] class %s: %zu cases through mrmpd, %d failed\n", cls.c_str(), cases.size(),
              failures);

  // After all of it, a good request is solved.
  const Scenario sc = io::load_scenario(example("demo.yaml"));
  auto status = team->wait(team->submit(request_from(sc)), 60s);
  ASSERT_TRUE(status) << daemon->log();
  ASSERT_EQ(status->state, mrmp_msg_STATE_SOLVED) << status->error_code << ": " << status->message;
  expect_valid(sc, msg::assemble_plan(team->plans(*status, 10s)));
  EXPECT_TRUE(daemon->running());
}

INSTANTIATE_TEST_SUITE_P(Classes, HostileService,
                         ::testing::Values("yaml", "numbers", "geometry", "mesh", "urdf"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace mrmp::test
