// Keeps docs/formats.md, the reference of the scenario, workspace and plan
// formats, in sync with the loader and the plan reader: every ```yaml block
// of the page loads (a `# workspace` first line: with agents optional), every
// block whose first line is `# invalid: TEXT` is refused with a ScenarioError
// whose message contains TEXT, every ```json block is read by the plan reader
// (a solved plan also passes the validator against the last scenario above
// it), and the page names every planner option the loader accepts and every
// field the plan writer writes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mrmp/core/plan_validator.h"
#include "mrmp/core/planner_options.h"
#include "mrmp/io/plan_json.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp::io {
namespace {

const std::string kDoc = std::string(MRMP_SOURCE_DIR) + "/docs/formats.md";
// Files the examples name (meshes/shelf.stl, urdf/planar_arm.urdf) resolve here.
const std::string kExamples = std::string(MRMP_SOURCE_DIR) + "/examples";

// A fenced code block of the page.
struct Block {
  std::string lang;  // "yaml", "json", ...
  std::string text;  // between the fences
  int line = 0;      // 1-based line of the opening fence in the page
  int number = 0;    // 1-based among the page's yaml and json blocks
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::vector<Block> code_blocks(const std::string& page) {
  std::vector<Block> out;
  std::istringstream in(page);
  std::string line;
  std::optional<Block> open;
  int n = 0;
  int numbered = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.rfind("```", 0) != 0) {
      if (open) open->text += line + "\n";
      continue;
    }
    if (open) {  // a closing fence
      if (open->lang == "yaml" || open->lang == "json") {
        open->number = ++numbered;
        out.push_back(std::move(*open));
      }
      open.reset();
    } else {
      open = Block{line.substr(3), "", n, 0};
    }
  }
  EXPECT_FALSE(open) << "docs/formats.md:" << (open ? open->line : 0) << ": unclosed code block";
  return out;
}

std::string first_line(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

bool is_invalid(const Block& b) {
  return first_line(b.text).rfind("# invalid:", 0) == 0;
}
bool is_workspace(const Block& b) {
  return first_line(b.text) == "# workspace";
}

// The error an `# invalid:` block expects: the rest of its first line.
std::string expected_error(const Block& b) {
  std::string e = first_line(b.text).substr(std::string("# invalid:").size());
  const size_t from = e.find_first_not_of(' ');
  return from == std::string::npos ? "" : e.substr(from);
}

std::string source_of(const Block& b) {
  return "docs/formats.md block " + std::to_string(b.number);
}

std::string where(const Block& b) {
  return "the ```" + b.lang + " block at docs/formats.md:" + std::to_string(b.line);
}

const std::vector<Block>& page_blocks() {
  static const std::vector<Block> blocks = code_blocks(read_file(kDoc));
  return blocks;
}

// Every object key of `j` (recursively), but not those of `roadmap_vertices`,
// which are agent ids.
void collect_keys(const nlohmann::json& j, std::set<std::string>* out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      out->insert(key);
      if (key != "roadmap_vertices") collect_keys(value, out);
    }
  } else if (j.is_array()) {
    for (const auto& v : j) collect_keys(v, out);
  }
}

TEST(FormatsDoc, HasTheExamples) {
  int valid = 0, workspaces = 0, invalid = 0, json = 0;
  for (const Block& b : page_blocks()) {
    if (b.lang == "json") {
      ++json;
    } else if (is_invalid(b)) {
      ++invalid;
    } else {
      ++valid;
      if (is_workspace(b)) ++workspaces;
    }
  }
  // Fewer than these means examples were deleted (or their fences broken).
  EXPECT_GE(valid + invalid + json, 5);
  EXPECT_GE(valid, 4) << "scenario examples that load";
  EXPECT_GE(workspaces, 1) << "`# workspace` examples";
  EXPECT_GE(invalid, 5) << "`# invalid:` examples";
  EXPECT_GE(json, 1) << "plan examples";
}

TEST(FormatsDoc, YamlExamplesLoad) {
  for (const Block& b : page_blocks()) {
    if (b.lang != "yaml" || is_invalid(b)) continue;
    SCOPED_TRACE(where(b));
    const bool require_agents = !is_workspace(b);
    try {
      const Scenario sc = parse_scenario(b.text, source_of(b), kExamples, require_agents);
      EXPECT_FALSE(sc.robot_models.empty());
      if (require_agents) {
        EXPECT_FALSE(sc.agents.empty());
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << "does not load: " << e.what();
    }
  }
}

TEST(FormatsDoc, InvalidExamplesAreRefusedWithTheirMessage) {
  for (const Block& b : page_blocks()) {
    if (b.lang != "yaml" || !is_invalid(b)) continue;
    SCOPED_TRACE(where(b));
    const std::string expected = expected_error(b);
    ASSERT_FALSE(expected.empty()) << "`# invalid:` needs the expected error after it";
    try {
      parse_scenario(b.text, source_of(b), kExamples, true);
      ADD_FAILURE() << "loads, but should fail with '" << expected << "'";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
          << "the error is\n  " << e.what() << "\nnot one containing\n  " << expected;
      EXPECT_EQ(e.file(), source_of(b));
    } catch (const std::exception& e) {
      ADD_FAILURE() << "fails with an exception that is not a ScenarioError: " << e.what();
    }
  }
}

TEST(FormatsDoc, JsonExamplesAreReadByThePlanReader) {
  std::optional<Scenario> scenario;  // the last scenario with agents above
  for (const Block& b : page_blocks()) {
    SCOPED_TRACE(where(b));
    if (b.lang == "yaml") {
      if (!is_invalid(b) && !is_workspace(b)) {
        try {
          scenario = parse_scenario(b.text, source_of(b), kExamples, true);
        } catch (const std::exception&) {
          scenario.reset();  // YamlExamplesLoad reports it
        }
      }
      continue;
    }
    Plan plan;
    try {
      plan = plan_from_json(nlohmann::json::parse(b.text));
    } catch (const std::exception& e) {
      ADD_FAILURE() << "the plan reader refuses it: " << e.what();
      continue;
    }
    if (plan.status != Status::kSolved) {
      EXPECT_TRUE(plan.error.has_value()) << "a plan that is not solved says why in `error`";
      continue;
    }
    ASSERT_TRUE(scenario.has_value()) << "a solved plan needs a scenario above it to answer";
    const ValidationReport report = validate_plan(*scenario, plan);
    EXPECT_FALSE(report.violation) << "the plan does not answer the scenario above it: "
                                   << (report.violation ? report.violation->message : "");
  }
}

// The page's table of planner options is the one the option table
// (planner_options.h) generates, between its two markers: the loader, the
// writer, the DDS mapping and check_request read that table too, so the docs
// cannot drift from them. MRMP_WRITE_DOCS=1 rewrites the page's copy.
TEST(FormatsDoc, PlannerOptionTableIsTheGeneratedOne) {
  const std::string begin = "<!-- planner options: generated by planner_options_markdown() -->\n";
  const std::string end = "<!-- end of planner options -->";
  std::string page = read_file(kDoc);
  const size_t from = page.find(begin);
  const size_t to = page.find(end);
  ASSERT_NE(from, std::string::npos) << "docs/formats.md lacks the marker " << begin;
  ASSERT_NE(to, std::string::npos) << "docs/formats.md lacks the marker " << end;
  ASSERT_LT(from, to);
  const std::string table = planner_options_markdown();
  const std::string current = page.substr(from + begin.size(), to - from - begin.size());
  if (current != table && std::getenv("MRMP_WRITE_DOCS")) {
    page.replace(from + begin.size(), current.size(), table);
    std::ofstream(kDoc, std::ios::binary) << page;
    return;
  }
  EXPECT_EQ(current, table) << "docs/formats.md's option table is stale: run the test with "
                               "MRMP_WRITE_DOCS=1";
}

// Every option of the table loads from a document in its block, and one the
// mode ignores is refused, naming the option and the mode.
TEST(FormatsDoc, EveryTableOptionLoadsInItsBlock) {
  const std::string head = R"(workspace: {name: w, bounds: {min: [0, 0, 0], max: [4, 4, 1]}}
robot_models:
  box: {kind: holonomic_2d, geometry: [{shape: box, size: [0.5, 0.5, 0.5]}], max_velocity: [1, 1]}
agents: [{id: a, model: box, start: [0.5, 0.5], goal: [3.5, 3.5]}]
)";
  for (const OptionSpec& spec : planner_option_table()) {
    SCOPED_TRACE(std::string(spec.key));
    for (PlannerMode mode : {PlannerMode::kExact, PlannerMode::kFocal, PlannerMode::kAnytime}) {
      PlannerOptions d;
      if (mode == PlannerMode::kFocal) d.set_focal(kDefaultFocalBound);
      const std::string key(spec.key);
      const size_t dot = key.find('.');
      const std::string value = spec.key == "mode" ? to_string(mode) : spec.get(d);
      std::string planner = "planner:\n  mode: " + std::string(to_string(mode)) + "\n";
      if (spec.key != "mode") {
        planner += dot == std::string::npos ? "  " + key + ": " + value + "\n"
                                            : "  " + key.substr(0, dot) + ": {" +
                                                  key.substr(dot + 1) + ": " + value + "}\n";
      }
      if (option_applies(spec, mode)) {
        EXPECT_NO_THROW(parse_scenario(head + planner, "t.yaml", std::string("."))) << planner;
      } else {
        try {
          parse_scenario(head + planner, "t.yaml", std::string("."));
          ADD_FAILURE() << "accepted in " << to_string(mode) << " mode: " << planner;
        } catch (const ScenarioError& e) {
          EXPECT_NE(std::string(e.what()).find("planner." + key), std::string::npos) << e.what();
          EXPECT_NE(std::string(e.what()).find("used only in"), std::string::npos) << e.what();
        }
      }
    }
  }
}

TEST(FormatsDoc, NamesEveryPlanField) {
  // A plan with every optional part, so that the writer writes every field.
  Plan plan;
  plan.status = Status::kTimeout;
  plan.agents.push_back(AgentPath{"a", {Waypoint{0.0, Config::Zero(2)}}});
  plan.error = PlanError{"timeout", "out of time", "a"};
  plan.stats.roadmap_vertices["a"] = 1;
  plan.stats.portfolio_member = 0;
  plan.stats.reused = true;
  std::set<std::string> keys;
  collect_keys(plan_to_json(plan), &keys);
  const std::string page = read_file(kDoc);
  for (const std::string& key : keys) {
    EXPECT_NE(page.find("`" + key + "`"), std::string::npos)
        << "plan field '" << key << "' is not documented in docs/formats.md";
  }
}

}  // namespace
}  // namespace mrmp::io
