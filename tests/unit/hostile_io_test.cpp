// Hostile input to the io library (issue 32): strict YAML and JSON, caps on
// what a document asks for, files that are not regular files, meshes that
// overflow once scaled or placed, and URDFs whose joints do not form a tree.
// Every case asserts the error type, the field path, the problem and, where
// there is one, the line; and that nothing but the reader's own error type
// escapes.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

#include "mrmp/io/file_access.h"
#include "mrmp/io/mesh_loader.h"
#include "mrmp/io/plan_json.h"
#include "mrmp/io/scenario_loader.h"
#include "mrmp/io/urdf_loader.h"
#include "mrmp/io/workspace_bundle.h"

namespace mrmp::io {
namespace {

namespace fs = std::filesystem;

const std::string kExamples = std::string(MRMP_SOURCE_DIR) + "/examples";
const char* const kSource = "hostile.yaml";

const std::string kBase =
    "workspace:\n"                                                      // 1
    "  name: cell\n"                                                    // 2
    "  bounds: {min: [0, 0, 0], max: [10, 10, 2]}\n"                    // 3
    "  obstacles:\n"                                                    // 4
    "    - {shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}\n"   // 5
    "robot_models:\n"                                                   // 6
    "  agv:\n"                                                          // 7
    "    kind: planar\n"                                                // 8
    "    geometry: [{shape: box, size: [0.8, 0.6, 0.5]}]\n"             // 9
    "    max_velocity: [1.0, 1.0, 1.5]\n"                               // 10
    "agents:\n"                                                         // 11
    "  - {id: a1, model: agv, start: [1, 1, 0], goal: [9, 9, 1.57]}\n"  // 12
    "planner:\n"                                                        // 13
    "  time_step: 0.2\n";                                               // 14

const std::string kTriangle =
    "solid t\n"
    " facet normal 0 0 1\n  outer loop\n"
    "   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
    "  endloop\n endfacet\n"
    "endsolid t\n";

const std::string kDegenerate =
    "solid d\n"
    " facet normal 0 0 1\n  outer loop\n"
    "   vertex 0 0 0\n   vertex 1 0 0\n   vertex 2 0 0\n"
    "  endloop\n endfacet\n"
    "endsolid d\n";

std::string edit(const std::string& base, const std::string& from, const std::string& to) {
  const size_t at = base.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the base text";
  if (at == std::string::npos) return base;
  std::string out = base;
  out.replace(at, from.size(), to);
  return out;
}

// Parses `text`, expecting a ScenarioError for `field` at `line` (0: none)
// whose problem contains `problem`.
void expect_error(const std::string& text, const std::string& field, const std::string& problem,
                  int line, const FileAccess& files = FileAccess::unconfined(kExamples)) {
  try {
    parse_scenario(text, kSource, files);
    ADD_FAILURE() << "no error; expected " << field << ": " << problem;
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), kSource) << what;
    EXPECT_EQ(e.field(), field) << what;
    EXPECT_NE(e.problem().find(problem), std::string::npos) << "problem: " << e.problem();
    EXPECT_EQ(e.line(), line) << what;
    const std::string prefix =
        std::string(kSource) + (line > 0 ? ":" + std::to_string(line) : "") + ": " + field + ": ";
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ScenarioError, got another exception: " << e.what();
  }
}

TEST(HostileYaml, BaseParses) {
  EXPECT_NO_THROW(parse_scenario(kBase, kSource, kExamples));
}

// ------------------------------------------------------------ duplicate keys

TEST(HostileYaml, DuplicateTopLevelKey) {
  const std::string text = kBase + "planner:\n  time_step: 0.5\n";
  expect_error(text, "planner", "duplicate key 'planner' (first at line 13)", 15);
}

TEST(HostileYaml, DuplicateKeyInAnAgent) {
  const std::string text =
      edit(kBase, "goal: [9, 9, 1.57]}", "goal: [9, 9, 1.57], start: [2, 2, 0]}");
  expect_error(text, "agents[0].start", "duplicate key 'start' (first at line 12)", 12);
}

TEST(HostileYaml, DuplicateKeyInAModel) {
  const std::string text =
      edit(kBase, "    kind: planar\n", "    kind: planar\n    kind: free_flyer\n");
  expect_error(text, "robot_models.agv.kind", "duplicate key 'kind' (first at line 8)", 9);
}

TEST(HostileYaml, TwoModelsOfOneName) {
  // Before: "agents[0].start: expected 3 values", the second model silently winning.
  const std::string text = edit(kBase, "agents:\n",
                                "  agv:\n"
                                "    kind: holonomic_2d\n"
                                "    geometry: [{shape: sphere, radius: 0.3}]\n"
                                "    max_velocity: [1, 1]\n"
                                "agents:\n");
  expect_error(text, "robot_models.agv", "duplicate key 'agv' (first at line 7)", 11);
}

TEST(HostileYaml, DuplicateKeyInAPose) {
  const std::string text =
      edit(kBase, "pose: {xyz: [5, 5, 0.5]}", "pose: {xyz: [5, 5, 0.5], xyz: [1, 1, 1]}");
  expect_error(text, "workspace.obstacles[0].pose.xyz", "duplicate key 'xyz' (first at line 5)", 5);
}

TEST(HostileYaml, DuplicatePlannerOption) {
  const std::string text = kBase + "  time_step: 0.1\n";
  expect_error(text, "planner.time_step", "duplicate key 'time_step' (first at line 14)", 15);
}

TEST(HostileYaml, TwoAgentsOfOneIdAreStillRefused) {
  const std::string text = kBase.substr(0, kBase.find("planner:")) +
                           "  - {id: a1, model: agv, start: [1, 5, 0], goal: [9, 5, 0]}\n";
  expect_error(text, "agents[1].id", "duplicate agent id 'a1'", 13);
}

// ------------------------------------------------------------ complex keys

TEST(HostileYaml, ComplexKeysAreRefusedWithTheirLine) {
  // Before: YAML::TypedBadConversion escaped the loader.
  expect_error(kBase + "? [a, b]\n: 1\n", "(document)",
               "a key must be a plain scalar, not a sequence", 15);
  expect_error(kBase + "? {a: 1}\n: 1\n", "(document)", "not a mapping", 15);
  expect_error(edit(kBase, "  name: cell\n", "  name: cell\n  [x]: 1\n"), "workspace",
               "a key must be a plain scalar, not a sequence", 3);
  expect_error(edit(kBase, "    kind: planar\n", "    kind: planar\n    ~: 1\n"),
               "robot_models.agv", "a key must be a plain scalar, not null", 9);
  expect_error(edit(kBase, "  name: cell\n", "  name: &k cell\n  *k : 1\n"), "workspace",
               "a key must be a plain scalar, not an alias", 3);
}

// ------------------------------------------------------------ nesting depth

TEST(HostileYaml, DeepFlowNestingIsRefusedByDepthWithTheLine) {
  // Before: 100k-deep nesting gave "YAML syntax error: bad file" on the wrong line.
  const std::string text =
      kBase + "extra: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  try {
    parse_scenario(text, kSource, kExamples);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 15) << e.what();
    EXPECT_NE(e.problem().find("nested more than 32 levels deep"), std::string::npos) << e.what();
    EXPECT_EQ(e.field().rfind("extra[0][0]", 0), 0u) << e.what();
  }
}

TEST(HostileYaml, UnbalancedDeepNestingIsRefusedOnItsLine) {
  // yaml-cpp takes "[[" without closing brackets as a flow mapping whose key
  // is a sequence: refused as a complex key, on the line of the brackets
  // (before: "YAML syntax error: bad file" on the wrong line).
  expect_error(kBase + "extra: " + std::string(100000, '[') + "\n", "extra[0]",
               "a key must be a plain scalar, not a sequence", 15);
}

TEST(HostileYaml, DeepBlockNestingIsRefusedByDepth) {
  std::string deep;
  for (int i = 0; i < 5000; ++i) deep += "- ";
  deep += "x\n";
  const std::string text = kBase + "extra:\n" + deep;
  try {
    parse_scenario(text, kSource, kExamples);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 16) << e.what();
    EXPECT_NE(e.problem().find("nested more than 32 levels deep"), std::string::npos) << e.what();
  }
}

TEST(HostileYaml, NestingWithinTheCapIsNotRefusedForDepth) {
  // 31 levels under the root: an unknown field, not a depth error.
  const std::string text = kBase + "extra: " + std::string(31, '[') + std::string(31, ']') + "\n";
  expect_error(text, "extra", "unknown field", 15);
}

TEST(HostileYaml, ASecondDocumentIsRefused) {
  expect_error(kBase + "---\nfoo: 1\n", "(document)", "a second YAML document", 15);
}

TEST(HostileYaml, AliasBombsAreRefusedByTheirExpandedSize) {
  // Nine levels of ten aliases each: 10^9 nodes in a few hundred bytes.
  std::string text = kBase + "extra:\n  l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    text += "  l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + prev;
    text += "]\n";
  }
  try {
    parse_scenario(text, kSource, kExamples);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(e.problem().find("more than 500000 nodes with its aliases expanded"),
              std::string::npos)
        << e.what();
    EXPECT_GE(e.line(), 16) << e.what();
  }
  // A few aliases are fine (and the reader still sees through them).
  const std::string shared =
      edit(kBase, "    geometry: [{shape: box, size: [0.8, 0.6, 0.5]}]",
           "    geometry: [&body {shape: box, size: [0.8, 0.6, 0.5]}, *body]");
  EXPECT_EQ(parse_scenario(shared, kSource, kExamples).robot_models.at("agv")->shapes().size(), 2u);
}

TEST(HostileYaml, AnAliasInsideItsOwnNodeIsRefused) {
  expect_error(edit(kBase, "  obstacles:\n", "  obstacles: &o\n    - *o\n"),
               "workspace.obstacles[0]", "an alias inside the node it names (a cycle)", 5);
}

TEST(HostileYaml, InvalidUtf8AndNulAreRefusedWithTheLine) {
  // Before: taken into names and ids, then JSON output threw type_error 316.
  expect_error(edit(kBase, "name: cell", "name: ce\xffll"), "(document)",
               "invalid UTF-8 (byte 0xFF)", 2);
  expect_error(edit(kBase, "id: a1", "id: a\xc0\xb1"), "(document)", "invalid UTF-8 (byte 0xC0)",
               12);  // an overlong '1'
  expect_error(edit(kBase, "id: a1", "id: a\xed\xa0\x80"), "(document)",
               "invalid UTF-8 (byte 0xED)",
               12);  // a surrogate
  expect_error(edit(kBase, "  time_step: 0.2\n", "  time_step: 0.2\n  # \xe2\x82\n"), "(document)",
               "invalid UTF-8", 15);  // cut short, in a comment
  expect_error(kBase + std::string("  seed: 1") + '\0' + "2\n", "(document)", "a NUL byte", 15);
  // Valid UTF-8 and a byte order mark are fine.
  EXPECT_NO_THROW(parse_scenario(
      "\xEF\xBB\xBF" + edit(kBase, "name: cell", "name: \xc3\xa9t\xc3\xa9"), kSource, kExamples));
}

TEST(HostileYaml, AnUnclosedQuoteIsASyntaxError) {
  // Before: yaml-cpp took the rest of the file as the name.
  expect_error(edit(kBase, "name: cell", "name: \"cell"), "(document)",
               "YAML syntax error: a quoted string is not closed", 2);
  expect_error(edit(kBase, "name: cell", "name: 'it''s"), "(document)",
               "a quoted string is not closed", 2);
  EXPECT_NO_THROW(
      parse_scenario(edit(kBase, "name: cell", "name: 'it''s \\ \"a\" cell'"), kSource, kExamples));
  EXPECT_NO_THROW(
      parse_scenario(edit(kBase, "name: cell", "name: \"a \\\" \\\\ cell\""), kSource, kExamples));
  EXPECT_NO_THROW(parse_scenario("\xEF\xBB\xBF" + edit(kBase, "name: cell", "name: \"cell\""),
                                 kSource, kExamples));
}

// ------------------------------------------------------------ caps

TEST(HostileYaml, ObstacleCountIsCappedBeforeTheWork) {
  std::string text =
      edit(kBase, "    - {shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}\n", "");
  std::string list = "    - {shape: sphere, radius: 0.1}\n";
  std::string obstacles;
  obstacles.reserve(list.size() * (kMaxObstacles + 1));
  for (size_t i = 0; i <= kMaxObstacles; ++i) obstacles += list;
  text = edit(text, "  obstacles:\n", "  obstacles:\n" + obstacles);
  expect_error(text, "workspace.obstacles", "more than 20000 obstacles (the cap is 20000)",
               5 + static_cast<int>(kMaxObstacles));
}

TEST(HostileYaml, ChainJointCountIsCapped) {
  std::string joints;
  for (size_t i = 0; i <= kMaxChainJoints; ++i)
    joints += "      - {axis: [0, 0, 1], limits: [-1, 1], max_velocity: 1}\n";
  const std::string text =
      "workspace: {name: w, bounds: {min: [0, 0, 0], max: [6, 6, 2]}}\n"
      "robot_models:\n"
      "  crane:\n"
      "    kind: serial_chain\n"
      "    joints:\n" +
      joints + "agents: []\n";
  expect_error(text, "robot_models.crane.joints", "more than 64 joints (the cap is 64)",
               6 + static_cast<int>(kMaxChainJoints));
}

TEST(HostileYaml, TimeStepBelowTheFloor) {
  expect_error(edit(kBase, "time_step: 0.2", "time_step: 1e-9"), "planner.time_step",
               "got 1e-9, below the floor of 1e-3 s", 14);
}

TEST(HostileYaml, HugeNumbersAreRefusedWithTheBound) {
  expect_error(edit(kBase, "start: [1, 1, 0]", "start: [1, 1, 1e300]"), "agents[0].start[2]",
               "got 1e300, beyond the bound |value| <= 1e6 (m or rad)", 12);
  expect_error(edit(kBase, "size: [1, 1, 1]", "size: [1, 1e7, 1]"),
               "workspace.obstacles[0].size[1]", "got 1e7, beyond the bound |value| <= 1e6", 5);
  expect_error(edit(kBase, "xyz: [5, 5, 0.5]", "xyz: [5, -2e6, 0.5]"),
               "workspace.obstacles[0].pose.xyz[1]", "beyond the bound", 5);
}

// ------------------------------------------------------------ no foreign exception escapes

TEST(HostileYaml, OnlyScenarioErrorEscapes) {
  const std::vector<std::string> texts = {
      "{[]}",
      "? [x]\n: y\n",
      "workspace: {name: [1, 2], bounds: 3}\n",
      "workspace: !!binary AAAA\n",
      "&a [*a]\n",
      "workspace: *nope\n",
      "robot_models: {? [a]: 1}\n",
      "%YAML 9.9\n---\nx: 1\n",
      "\t\x01\xff\n",
      "planner: {seed: 99999999999999999999999}\n",
      std::string(70000, '{'),
      std::string(70000, '-') + " x",
  };
  for (const std::string& t : texts) {
    try {
      parse_scenario(t, kSource, FileAccess::bundle({}), false);
    } catch (const ScenarioError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "escaped: " << e.what() << " for " << t.substr(0, 60);
    }
  }
  // Random mutations of a valid document.
  std::mt19937 rng(32);
  const std::string chars = "[]{}:,-?*&!|>'\"#\n 0a.";
  for (int i = 0; i < 3000; ++i) {
    std::string t = kBase;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      const size_t at = rng() % t.size();
      switch (rng() % 3) {
        case 0:
          t[at] = chars[rng() % chars.size()];
          break;
        case 1:
          t.insert(at, 1, chars[rng() % chars.size()]);
          break;
        default:
          t.erase(at, 1 + rng() % 8);
          break;
      }
    }
    try {
      parse_scenario(t, kSource, FileAccess::bundle({}), false);
    } catch (const ScenarioError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "escaped: " << e.what() << " for\n" << t;
    }
  }
}

// ------------------------------------------------------------ files

class HostileFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mrmp-hostile-io-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "meshes");
    fs::create_directories(dir_ / "urdf");
    fs::copy_file(kExamples + "/meshes/shelf.stl", dir_ / "meshes/shelf.stl");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

void expect_load_error(const std::string& path, const std::string& problem,
                       const FileLimits& limits = {}) {
  try {
    load_scenario(path, limits);
    ADD_FAILURE() << "no error for " << path;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "(file)") << e.what();
    EXPECT_EQ(e.line(), 0) << e.what();
    EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
  }
}

TEST_F(HostileFiles, DevicesFifosAndDirectoriesAreRefusedByName) {
  // Before: /dev/zero was read without end (4 GB, then abort).
  expect_load_error("/dev/zero", "/dev/zero is a character device, not a regular file");
  expect_load_error("/dev/urandom", "/dev/urandom is a character device, not a regular file");
  expect_load_error(dir_.string(), dir_.string() + " is a directory, not a regular file");
  const std::string fifo = (dir_ / "pipe.yaml").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  expect_load_error(fifo, fifo + " is a FIFO (named pipe), not a regular file");  // no hang
  expect_load_error((dir_ / "missing.yaml").string(), "cannot open file");
  // Through a symbolic link too: the type is that of the target.
  fs::create_symlink("/dev/zero", dir_ / "zero.yaml");
  expect_load_error((dir_ / "zero.yaml").string(), "is a character device, not a regular file");
  EXPECT_THROW(load_workspace("/dev/zero"), ScenarioError);
  EXPECT_THROW(load_workspace_confined("/dev/zero"), ScenarioError);
  EXPECT_THROW(read_bundle("/dev/zero"), ScenarioError);
}

TEST_F(HostileFiles, ScenarioFileSizeIsCapped) {
  const std::string path = write("big.yaml", kBase + "# " + std::string(200, 'x') + "\n");
  FileLimits limits;
  limits.max_scenario_bytes = 100;
  expect_load_error(path, "bytes, over the limit of 100", limits);
  EXPECT_NO_THROW(load_scenario(path));
}

TEST_F(HostileFiles, ReadRegularFileReadsAtMostTheCap) {
  const std::string path = write("f.bin", std::string(1000, 'a'));
  EXPECT_EQ(read_regular_file(path, 1000).size(), 1000u);
  try {
    read_regular_file(path, 999);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("1000 bytes, over the limit of 999"), std::string::npos)
        << e.what();
  }
  // A device is refused before it is opened, whatever the cap.
  try {
    read_regular_file("/dev/zero", 1u << 30);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "/dev/zero is a character device, not a regular file");
  }
}

TEST_F(HostileFiles, MeshAndUrdfPathsThatAreDevicesAreRefused) {
  fs::create_symlink("/dev/zero", dir_ / "meshes/zero.stl");
  const std::string text = edit(kBase, "{shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}",
                                "{shape: mesh, file: meshes/zero.stl}");
  expect_error(text, "workspace.obstacles[0].file", "is a character device, not a regular file", 5,
               FileAccess::unconfined(dir_.string()));
  EXPECT_THROW(load_mesh("/dev/zero.stl"), std::runtime_error);
}

TEST_F(HostileFiles, AMeshOpensNoOtherFile) {
  // Before: an OBJ's mtllib was opened through assimp's own file system (it
  // read /etc/shadow, run as root, as a material library).
  write("secret.mtl", "newmtl leak\nKd 1 0 0\n");
  write("meshes/m.obj", "mtllib " + (dir_ / "secret.mtl").string() +
                            "\nusemtl leak\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write("meshes/etc.obj", "mtllib /etc/passwd\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  for (const char* mesh : {"meshes/m.obj", "meshes/etc.obj"}) {
    const std::string text = edit(kBase, "{shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}",
                                  std::string("{shape: mesh, file: ") + mesh + "}");
    const Scenario sc = parse_scenario(text, kSource, FileAccess::unconfined(dir_.string()));
    EXPECT_EQ(sc.workspace.obstacles.at(0).mesh->triangles.size(), 1u) << mesh;
  }
}

TEST_F(HostileFiles, BundleRefusalsNameTheFieldAndLine) {
  write("meshes/tri.stl", kTriangle);
  const std::string text = edit(kBase, "{shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}",
                                "{shape: mesh, file: " + (dir_ / "meshes/tri.stl").string() + "}");
  const std::string path = write("abs.yaml", text);
  try {
    read_bundle(path);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "workspace.obstacles[0].file") << e.what();
    EXPECT_EQ(e.line(), 5) << e.what();
    EXPECT_NE(e.problem().find("relative paths inside the document's directory"), std::string::npos)
        << e.what();
  }
  fs::create_symlink("/dev/zero", dir_ / "meshes/zero.stl");
  const std::string zero =
      write("zero.yaml",
            edit(kBase, "{shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}",
                 "{shape: box, size: [1, 1, 1]}\n    - {shape: mesh, file: meshes/tri.stl}"));
  EXPECT_EQ(read_bundle(zero).files.size(), 1u);
}

TEST_F(HostileFiles, PlanFilesThatAreDevicesOrTooLargeAreRefused) {
  try {
    load_plan("/dev/zero");
    ADD_FAILURE() << "no error";
  } catch (const PlanFileError& e) {
    EXPECT_EQ(e.field(), "(file)");
    EXPECT_NE(std::string(e.what()).find("/dev/zero is a character device, not a regular file"),
              std::string::npos)
        << e.what();
  }
  const std::string path = write("plan.json", R"({"status": "infeasible", "time_step": 0.1})");
  FileLimits limits;
  limits.max_plan_bytes = 10;
  EXPECT_THROW(load_plan(path, limits), PlanFileError);
  EXPECT_EQ(load_plan(path).status, Status::kInfeasible);
}

// ------------------------------------------------------------ meshes after scale and pose

TEST_F(HostileFiles, MeshScaledToOverflowNamesTheScale) {
  write("meshes/tri.stl", kTriangle);
  const std::string obstacle = "{shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}";
  // Each factor within the bound, the scaled vertex (2 x 1e6) not.
  write("meshes/two.stl",
        "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 2 0 0\n"
        "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n");
  expect_error(edit(kBase, obstacle, "{shape: mesh, file: meshes/two.stl, scale: [1e6, 1e6, 1e6]}"),
               "workspace.obstacles[0].scale", "vertex 1, scaled, is at (2000000, 0, 0)", 5,
               FileAccess::unconfined(dir_.string()));
  // A file whose own coordinates are huge (3e38, a float's largest) and no
  // scale: the file's fault.
  write("meshes/huge.stl",
        "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 3e38 0 0\n"
        "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n");
  expect_error(edit(kBase, obstacle, "{shape: mesh, file: meshes/huge.stl}"),
               "workspace.obstacles[0].file", "beyond the bound |coordinate| <= 1e6 m", 5,
               FileAccess::unconfined(dir_.string()));
  // Robot geometry too.
  expect_error(edit(kBase, "geometry: [{shape: box, size: [0.8, 0.6, 0.5]}]",
                    "geometry: [{shape: mesh, file: meshes/two.stl, scale: [9e5, 1, 1]}]"),
               "robot_models.agv.geometry[0].scale", "beyond the bound |coordinate| <= 1e6 m", 9,
               FileAccess::unconfined(dir_.string()));
  // Within the bound once scaled, beyond it once placed.
  expect_error(edit(kBase, obstacle,
                    "{shape: mesh, file: meshes/tri.stl, scale: [9e5, 1, 1], "
                    "pose: {xyz: [5e5, 0, 0]}}"),
               "workspace.obstacles[0].pose", "beyond the bound |coordinate| <= 1e6 m", 5,
               FileAccess::unconfined(dir_.string()));
  // A factor past the bound is refused as a number.
  expect_error(edit(kBase, obstacle, "{shape: mesh, file: meshes/tri.stl, scale: [1, 1e300, 1]}"),
               "workspace.obstacles[0].scale[1]", "got 1e300, beyond the bound |value| <= 1e6", 5,
               FileAccess::unconfined(dir_.string()));
  // Scaled placed vertices at the bound are fine.
  EXPECT_NO_THROW(
      parse_scenario(edit(kBase, obstacle, "{shape: mesh, file: meshes/tri.stl, scale: [2, 2, 2]}"),
                     kSource, FileAccess::unconfined(dir_.string())));
}

TEST_F(HostileFiles, MeshScaledTooFarNamesTheVertexAndTheBound) {
  write("meshes/far.stl",
        "solid f\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 4e5 0 0\n"
        "   vertex 0 1 0\n  endloop\n endfacet\nendsolid f\n");
  const std::string text = edit(kBase, "{shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}",
                                "{shape: mesh, file: meshes/far.stl, scale: [3, 1, 1]}");
  try {
    parse_scenario(text, kSource, FileAccess::unconfined(dir_.string()));
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "workspace.obstacles[0].scale");
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(
        e.problem().find("scaled, is at (1200000, 0, 0), beyond the bound |coordinate| <= 1e6 m"),
        std::string::npos)
        << e.what();
  }
}

TEST_F(HostileFiles, DegenerateMeshIsRefused) {
  write("meshes/flat.stl", kDegenerate);
  expect_error(edit(kBase, "{shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}",
                    "{shape: mesh, file: meshes/flat.stl}"),
               "workspace.obstacles[0].file", "triangles has zero area once scaled", 5,
               FileAccess::unconfined(dir_.string()));
  // A triangle flattened by its scale.
  write("meshes/tri.stl", kTriangle);
  expect_error(edit(kBase, "{shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}",
                    "{shape: mesh, file: meshes/tri.stl, scale: [1, 1e-300, 1]}"),
               "workspace.obstacles[0].scale", "zero area once scaled", 5,
               FileAccess::unconfined(dir_.string()));
}

TEST_F(HostileFiles, DocumentTrianglesAreCountedAtEveryUse) {
  write("meshes/tri.stl", kTriangle);
  std::string obstacles;
  for (int i = 0; i < 5; ++i) obstacles += "    - {shape: mesh, file: meshes/tri.stl}\n";
  const std::string text =
      edit(kBase, "    - {shape: box, size: [1, 1, 1], pose: {xyz: [5, 5, 0.5]}}\n", obstacles);
  FileLimits limits;
  limits.max_document_triangles = 4;
  expect_error(text, "workspace.obstacles[4].file", "more than 4 triangles together", 9,
               FileAccess::unconfined(dir_.string(), limits));
  EXPECT_NO_THROW(parse_scenario(text, kSource, FileAccess::unconfined(dir_.string())));
}

// ------------------------------------------------------------ URDF sanity

std::string link(const std::string& name) {
  return "<link name=\"" + name +
         "\"><collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision></link>\n";
}
std::string joint(const std::string& name, const std::string& parent, const std::string& child,
                  const std::string& limits = "lower=\"-1\" upper=\"1\"") {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + child +
         "\"/><origin xyz=\"0.2 0 0\"/><axis xyz=\"0 0 1\"/><limit " + limits +
         " effort=\"1\" velocity=\"1\"/></joint>\n";
}
std::string robot(const std::string& body) {
  return "<robot name=\"r\">\n" + body + "</robot>\n";
}

std::string arm_scenario(const std::string& base, const std::string& tip) {
  return "workspace: {name: w, bounds: {min: [0, 0, 0], max: [6, 6, 2]}}\n"
         "robot_models:\n"
         "  arm: {kind: serial_chain, urdf: urdf/r.urdf, base_link: " +
         base + ", tip_link: " + tip +
         "}\n"
         "agents: []\n";
}

class HostileUrdf : public HostileFiles {
 protected:
  // The URDF `xml` as urdf/r.urdf, loaded from `base` to `tip`: expects a
  // ScenarioError on the model's urdf field (line 3) containing `problem`.
  void expect_urdf_error(const std::string& xml, const std::string& base, const std::string& tip,
                         const std::string& problem, const FileLimits& limits = {}) {
    write("urdf/r.urdf", xml);
    expect_error(arm_scenario(base, tip), "robot_models.arm.urdf", problem, 3,
                 FileAccess::unconfined(dir_.string(), limits));
  }
};

TEST_F(HostileUrdf, AValidChainLoads) {
  write("urdf/r.urdf",
        robot(link("a") + link("b") + link("c") + joint("j1", "a", "b") + joint("j2", "b", "c")));
  const Scenario sc =
      parse_scenario(arm_scenario("a", "c"), kSource, FileAccess::unconfined(dir_.string()), false);
  EXPECT_EQ(sc.robot_models.at("arm")->dof(), 2);
}

TEST_F(HostileUrdf, ASelfLoopIsRefusedByJointName) {
  expect_urdf_error(robot(link("a") + link("b") + joint("j1", "a", "b") + joint("loop", "b", "b")),
                    "a", "b", "joint 'loop' has link 'b' as both its parent and its child");
}

TEST_F(HostileUrdf, ACycleThroughTheTipIsRefusedBeforeAnyWalk) {
  // Before: the chain walk from the tip went round forever.
  expect_urdf_error(robot(link("a") + link("b") + link("c") + link("d") + joint("j1", "a", "b") +
                          joint("j2", "c", "d") + joint("j3", "d", "c")),
                    "a", "d", "form a cycle");
  expect_urdf_error(robot(link("a") + link("b") + link("c") + link("d") + joint("j1", "a", "b") +
                          joint("j2", "c", "d") + joint("j3", "d", "c")),
                    "a", "b", "'j2', 'j3' form a cycle");
}

TEST_F(HostileUrdf, ACycleOfEveryLinkIsNamed) {
  // urdfdom itself finds no root and says only that.
  expect_urdf_error(robot(link("a") + link("b") + link("c") + joint("j1", "a", "b") +
                          joint("j2", "b", "c") + joint("j3", "c", "a")),
                    "a", "c", "form a cycle");
}

TEST_F(HostileUrdf, ALinkWithTwoParentsIsRefused) {
  expect_urdf_error(robot(link("a") + link("b") + link("c") + joint("j1", "a", "b") +
                          joint("j2", "a", "c") + joint("j3", "b", "c")),
                    "a", "c", "link 'c' is the child of two joints, 'j2' and 'j3'");
}

TEST_F(HostileUrdf, LowerAboveUpperIsRefusedByJointName) {
  // Before: "start is invalid: outside_cspace".
  expect_urdf_error(
      robot(link("a") + link("b") + joint("wrist", "a", "b", "lower=\"1\" upper=\"-1\"")), "a", "b",
      "joint 'wrist' has its lower limit 1 above its upper limit -1");
  // Also off the chain.
  expect_urdf_error(robot(link("a") + link("b") + link("c") + joint("j1", "a", "b") +
                          joint("side", "a", "c", "lower=\"2\" upper=\"0\"")),
                    "a", "b", "joint 'side' has its lower limit 2 above its upper limit 0");
  // Equal limits leave no motion: refused as for inline joints.
  expect_urdf_error(
      robot(link("a") + link("b") + joint("stuck", "a", "b", "lower=\"0\" upper=\"0\"")), "a", "b",
      "joint 'stuck': lower limit must be below upper");
}

TEST_F(HostileUrdf, ATipNotBelowTheBaseIsRefused) {
  expect_urdf_error(
      robot(link("a") + link("b") + link("c") + joint("j1", "a", "b") + joint("j2", "a", "c")), "b",
      "c", "tip link 'c' is not below base link 'b'");
  expect_urdf_error(robot(link("a") + link("b") + joint("j1", "a", "b")), "b", "a",
                    "tip link 'a' is not below base link 'b'");
}

TEST_F(HostileUrdf, JointAndLinkCountsAreCapped) {
  std::string body = link("l0");
  for (int i = 1; i <= 5; ++i)
    body += link("l" + std::to_string(i)) +
            joint("j" + std::to_string(i), "l" + std::to_string(i - 1), "l" + std::to_string(i));
  FileLimits limits;
  limits.max_urdf_joints = 4;
  expect_urdf_error(robot(body), "l0", "l5",
                    "5 joint elements, over the cap of 4 (max_urdf_joints)", limits);
  limits = FileLimits();
  limits.max_urdf_links = 5;
  expect_urdf_error(robot(body), "l0", "l5", "6 link elements, over the cap of 5 (max_urdf_links)",
                    limits);
}

TEST_F(HostileUrdf, UrdfNumbersAreCheckedAfterTheTransform) {
  write("meshes/tri.stl", kTriangle);
  const std::string mesh_link =
      "<link name=\"b\"><collision><origin xyz=\"9e5 0 0\"/><geometry><mesh "
      "filename=\"../meshes/tri.stl\" scale=\"5e5 1 1\"/></geometry></collision></link>\n";
  expect_urdf_error(robot(link("a") + mesh_link + joint("j1", "a", "b")), "a", "b",
                    "link 'b': mesh");
  expect_urdf_error(
      robot(link("a") +
            "<link name=\"b\"><collision><geometry><sphere radius=\"1e300\"/></geometry>"
            "</collision></link>\n" +
            joint("j1", "a", "b")),
      "a", "b", "link 'b': sphere radius 1e+300 must be positive, finite and at most 1e6 m");
}

TEST_F(HostileUrdf, WhatUrdfdomDropsIsRefused) {
  // Before: urdfdom dropped a collision element it could not parse (a
  // radius or scale of "nan") and the arm planned without it.
  expect_urdf_error(
      robot("<link name=\"a\"><collision><geometry><sphere radius=\"nan\"/></geometry>"
            "</collision></link>\n" +
            link("b") + joint("j1", "a", "b")),
      "a", "b", "radius [nan] is not a valid float");
  write("meshes/tri.stl", kTriangle);
  expect_urdf_error(robot(link("a") +
                          "<link name=\"b\"><collision><geometry><mesh "
                          "filename=\"../meshes/tri.stl\" scale=\"nan 1 1\"/></geometry>"
                          "</collision></link>\n" +
                          joint("j1", "a", "b")),
                    "a", "b", "Could not parse collision element for Link [b]");
}

TEST_F(HostileUrdf, UnparsableUrdfSaysWhy) {
  expect_urdf_error("<robot name=\"r\"><link name=\"a\"/><joint name=\"j\" type=\"revolute\">", "a",
                    "a", "cannot parse URDF");
}

// ------------------------------------------------------------ plan JSON

const std::string kPlan = R"({
  "status": "solved",
  "time_step": 0.1,
  "agents": [
    {"id": "a", "waypoints": [{"t": 0, "q": [1, 2]}, {"t": 1, "q": [2, 2]}]},
    {"id": "b", "waypoints": [{"t": 0, "q": [1, 4]}, {"t": 0.5, "q": [1, 5]},
                              {"t": 0.7, "q": [1, 6]}, {"t": 1, "q": [2, 4]}]}
  ]
})";

void expect_plan_error(const std::string& text, const std::string& field,
                       const std::string& problem) {
  try {
    parse_plan(text, "plan.json");
    ADD_FAILURE() << "no error; expected " << field << ": " << problem;
  } catch (const PlanFileError& e) {
    EXPECT_EQ(e.file(), "plan.json");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("plan.json: " + field + ": ", 0), 0u) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected PlanFileError, got: " << e.what();
  }
}

TEST(HostileJson, BasePlanParses) {
  const Plan p = parse_plan(kPlan, "plan.json");
  ASSERT_EQ(p.agents.size(), 2u);
  EXPECT_EQ(p.agents[1].waypoints.size(), 4u);
}

TEST(HostileJson, TypeErrorsNameTheFieldPath) {
  expect_plan_error(edit(kPlan, R"({"t": 0.7,)", R"({"t": "0.7",)"), "agents[1].waypoints[2].t",
                    "expected a number, got string");
  // Before: a number for status named no field.
  expect_plan_error(edit(kPlan, R"("solved")", "3"), "status", "expected a string, got number");
  expect_plan_error(edit(kPlan, R"("id": "b")", R"("id": 7)"), "agents[1].id",
                    "expected a string, got number");
  expect_plan_error(edit(kPlan, R"("q": [1, 5])", R"("q": [1, "5"])"),
                    "agents[1].waypoints[1].q[1]", "expected a number, got string");
  expect_plan_error(edit(kPlan, R"("q": [1, 5])", R"("q": [1, null])"),
                    "agents[1].waypoints[1].q[1]", "expected a number, got null");
  expect_plan_error(edit(kPlan, R"("q": [1, 5])", R"("q": {})"), "agents[1].waypoints[1].q",
                    "expected a list, got object");
  expect_plan_error(edit(kPlan, R"("time_step": 0.1)", R"("time_step": [0.1])"), "time_step",
                    "expected a number, got array");
  expect_plan_error(
      edit(kPlan, R"("time_step": 0.1)", R"("time_step": 0.1, "stats": {"planning_time_s": "x"})"),
      "stats.planning_time_s", "expected a number, got string");
  expect_plan_error(edit(kPlan, R"("time_step": 0.1)", R"("time_step": 0.1, "error": "boom")"),
                    "error", "expected an object, got string");
  expect_plan_error(edit(kPlan, R"({"id": "a", )", R"({)"), "agents[0].id",
                    "missing required field");
  expect_plan_error("[1, 2]", "(document)", "expected an object, got array");
}

TEST(HostileJson, DuplicateKeysAreRefusedWithTheKeyPath) {
  expect_plan_error(edit(kPlan, R"("time_step": 0.1)", R"("time_step": 0.1, "time_step": 5)"),
                    "time_step", "duplicate key 'time_step'");
  expect_plan_error(edit(kPlan, R"({"t": 0.7,)", R"({"t": 0.7, "t": 0.9,)"),
                    "agents[1].waypoints[2].t", "duplicate key 't'");
  expect_plan_error(edit(kPlan, R"("id": "b")", R"("id": "b", "id": "c")"), "agents[1].id",
                    "duplicate key 'id'");
  // Both lines are named.
  expect_plan_error(edit(kPlan, R"("time_step": 0.1,)", "\"time_step\": 0.1,\n  \"time_step\": 5,"),
                    "time_step", "duplicate key 'time_step' at line 4 (first at line 3)");
}

std::string zeros(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += "[0]";
  return s;
}

TEST(HostileJson, NestingIsCapped) {
  // Named by the path of the 33rd level.
  expect_plan_error(std::string(100000, '['), zeros(32), "nested more than 32 levels deep");
  expect_plan_error(std::string(32, '[') + std::string(32, ']'), "(document)",
                    "expected an object, got array");
  // q is at level 6 (object, agents, agent, waypoints, waypoint, q).
  expect_plan_error(
      edit(kPlan, R"("q": [1, 5])", "\"q\": " + std::string(28, '[') + "1" + std::string(28, ']')),
      "agents[1].waypoints[1].q" + zeros(27), "nested more than 32 levels deep");
}

TEST(HostileJson, TimeStepMustBeFinitePositiveAndNotTiny) {
  // Before: std::invalid_argument aborted `mrmp validate`.
  expect_plan_error(edit(kPlan, R"("time_step": 0.1)", R"("time_step": 0)"), "time_step",
                    "must be positive");
  expect_plan_error(edit(kPlan, R"("time_step": 0.1)", R"("time_step": -1)"), "time_step",
                    "must be positive");
  expect_plan_error(edit(kPlan, R"("time_step": 0.1)", R"("time_step": 1e-9)"), "time_step",
                    "got 1e-09, below the floor of 1e-3 s");
  expect_plan_error(edit(kPlan, R"("time_step": 0.1)", R"("time_step": 1e400)"), "(document)",
                    "invalid JSON");
}

TEST(HostileJson, HorizonAndSizesAreCapped) {
  expect_plan_error(edit(kPlan, R"({"t": 1, "q": [2, 4]})", R"({"t": 1e12, "q": [2, 4]})"),
                    "agents[1].waypoints[3].t", "over the cap of 262144 time steps");
  std::string q = "[0";
  for (size_t i = 0; i < kMaxConfigurationSize; ++i) q += ", 0";
  q += "]";
  expect_plan_error(edit(kPlan, R"("q": [1, 5])", "\"q\": " + q), "agents[1].waypoints[1].q",
                    "65 numbers, over the cap of 64");
}

TEST(HostileJson, NoNlohmannExceptionEscapes) {
  for (const std::string& t :
       {std::string("{"), std::string("nul"), std::string("{\"status\": \"solved\"} x"),
        std::string("{\"status\": \"solved\", \"time_step\": 0.1, \"agents\": [1]}"),
        std::string("{\"status\": \"solved\", \"time_step\": 0.1, \"stats\": {\"reused\": 1}}"),
        std::string("\xff\xfe"), std::string(1000, '{')}) {
    EXPECT_THROW(parse_plan(t, "p.json"), PlanFileError) << t.substr(0, 40);
  }
  // From memory too: a NaN and a wrong type.
  nlohmann::json j = nlohmann::json::parse(kPlan);
  j["time_step"] = std::nan("");
  EXPECT_THROW(plan_from_json(j), PlanFileError);
  j = nlohmann::json::parse(kPlan);
  j["agents"][0]["waypoints"] = "none";
  EXPECT_THROW(plan_from_json(j), PlanFileError);
  // Random mutations.
  std::mt19937 rng(7);
  const std::string chars = "[]{}:,\"0e.-n ";
  for (int i = 0; i < 3000; ++i) {
    std::string t = kPlan;
    for (int k = 0; k < 1 + static_cast<int>(rng() % 4); ++k) {
      const size_t at = rng() % t.size();
      if (rng() % 2)
        t[at] = chars[rng() % chars.size()];
      else
        t.erase(at, 1 + rng() % 6);
    }
    try {
      parse_plan(t, "p.json");
    } catch (const PlanFileError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "escaped: " << e.what() << " for\n" << t;
    }
  }
}

TEST(HostileJson, LargePlansReadWhole) {
  // A large plan, of the size at which nlohmann's parser callback is far
  // slower than the SAX pass: it reads whole. Its speed is the hostile
  // suite's plan-200k-waypoints case (under a time cap), not a timed unit
  // test.
  std::string text =
      R"({"status": "solved", "time_step": 0.1, "agents": [{"id": "a", "waypoints": [)";
  for (int k = 0; k < 200000; ++k) {
    if (k) text += ", ";
    text += "{\"t\": " + std::to_string(k * 0.1) + ", \"q\": [0.5, 0.5]}";
  }
  text += "]}]}";
  const Plan p = parse_plan(text, "big.json");
  ASSERT_EQ(p.agents.size(), 1u);
  EXPECT_EQ(p.agents[0].waypoints.size(), 200000u);
  EXPECT_NEAR(p.agents[0].waypoints.back().t, 19999.9, 1e-6);
}

TEST(HostileJson, WrittenPlansReadBack) {
  Plan p = parse_plan(kPlan, "plan.json");
  const Plan again = plan_from_json(nlohmann::json::parse(plan_to_json(p).dump()));
  EXPECT_EQ(again.agents[1].waypoints[2].q, p.agents[1].waypoints[2].q);
}

}  // namespace
}  // namespace mrmp::io
