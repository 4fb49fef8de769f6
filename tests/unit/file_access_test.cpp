// io::FileAccess and what reads through it: confinement to folders, bundles
// in memory, the mesh formats and size limits, and URDF meshes that travel
// with a workspace bundle.
#include "mrmp/io/file_access.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "mrmp/core/identifier.h"
#include "mrmp/io/mesh_loader.h"
#include "mrmp/io/scenario_loader.h"
#include "mrmp/io/workspace_bundle.h"

namespace mrmp::io {
namespace {

namespace fs = std::filesystem;

const std::string kExamples = std::string(MRMP_SOURCE_DIR) + "/examples";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class FileAccessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mrmp-file-access-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "ws" / "meshes");
    fs::create_directories(dir_ / "ws" / "urdf");
    fs::copy_file(kExamples + "/meshes/shelf.stl", dir_ / "ws/meshes/shelf.stl");
    std::ofstream(dir_ / "secret.stl") << slurp(kExamples + "/meshes/shelf.stl");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(FileAccessTest, ConfinedResolvesOnlyUnderItsRoots) {
  const FileAccess a = FileAccess::confined((dir_ / "ws").string());
  EXPECT_EQ(a.resolve("", "meshes/shelf.stl"), (dir_ / "ws/meshes/shelf.stl").string());
  EXPECT_THROW(a.resolve("", "../secret.stl"), std::runtime_error);
  EXPECT_THROW(a.resolve("", (dir_ / "secret.stl").string()), std::runtime_error);
  EXPECT_THROW(a.resolve("", "/etc/hostname"), std::runtime_error);
  EXPECT_THROW(a.resolve("", "meshes/../../secret.stl"), std::runtime_error);
  // A symbolic link inside that points outside is outside.
  fs::create_symlink(dir_ / "secret.stl", dir_ / "ws/meshes/link.stl");
  EXPECT_THROW(a.resolve("", "meshes/link.stl"), std::runtime_error);
  // An extra root lets the operator allow a folder.
  const FileAccess b = FileAccess::confined((dir_ / "ws").string(), {dir_.string()});
  EXPECT_NO_THROW(b.resolve("", "../secret.stl"));
}

TEST_F(FileAccessTest, BundleResolvesOnlyShippedFiles) {
  const FileAccess a = FileAccess::bundle({{"meshes/shelf.stl", "x"}, {"urdf/arm.urdf", "y"}});
  EXPECT_EQ(a.resolve("", "meshes/./shelf.stl"), "meshes/shelf.stl");
  EXPECT_EQ(a.resolve("urdf/arm.urdf", "../meshes/shelf.stl"), "meshes/shelf.stl");
  EXPECT_EQ(a.read("meshes/shelf.stl"), "x");
  for (const char* bad : {"/etc/hostname", "../x", "meshes/../../x", "other.stl",
                          "package://arm/meshes/shelf.stl", ""}) {
    EXPECT_THROW(a.resolve("", bad), std::runtime_error) << bad;
  }
  EXPECT_THROW(a.resolve("urdf/arm.urdf", "../../meshes/shelf.stl"), std::runtime_error);
}

TEST_F(FileAccessTest, SizeLimitsAndMeshFormats) {
  FileLimits small;
  small.max_file_bytes = 100;
  const FileAccess a = FileAccess::confined((dir_ / "ws").string(), {}, small);
  EXPECT_THROW(a.read(a.resolve("", "meshes/shelf.stl")), std::runtime_error);
  const std::string stl = slurp(kExamples + "/meshes/shelf.stl");
  EXPECT_NO_THROW(parse_mesh(stl, "shelf.stl"));
  EXPECT_NO_THROW(parse_mesh(stl, "SHELF.STL"));
  for (const char* name : {"shelf.3ds", "shelf.blend", "shelf", "shelf.x"}) {
    EXPECT_THROW(parse_mesh(stl, name), std::runtime_error) << name;
  }
  FileLimits few;
  few.max_mesh_triangles = 2;
  EXPECT_THROW(parse_mesh(stl, "shelf.stl", few), std::runtime_error);
}

// A URDF whose link has a mesh: read_bundle ships the mesh by its path
// relative to the document, and the daemon's way of parsing (from the
// bundle, in memory) gives the same chain as reading the files from disk.
TEST_F(FileAccessTest, UrdfMeshesTravelWithTheBundle) {
  std::string urdf = slurp(kExamples + "/urdf/planar_arm.urdf");
  const std::string box = "<geometry><box size=\"0.8 0.12 0.12\"/></geometry>";
  ASSERT_NE(urdf.find(box), std::string::npos);
  urdf.replace(
      urdf.find(box), box.size(),
      "<geometry><mesh filename=\"../meshes/shelf.stl\" scale=\"0.1 0.1 0.1\"/></geometry>");
  std::ofstream(dir_ / "ws/urdf/arm.urdf") << urdf;
  std::string doc = slurp(kExamples + "/two-arms.yaml");
  doc = std::regex_replace(doc, std::regex("urdf/planar_arm.urdf"), "urdf/arm.urdf");
  std::ofstream(dir_ / "ws/arms.yaml") << doc;

  const WorkspaceBundle b = read_bundle((dir_ / "ws/arms.yaml").string());
  std::map<std::string, std::string> files;
  for (const BundleFile& f : b.files) files[f.path] = f.data;
  ASSERT_TRUE(files.count("urdf/arm.urdf"));
  ASSERT_TRUE(files.count("meshes/shelf.stl")) << "the URDF's mesh was not bundled";

  const Scenario from_disk = load_scenario((dir_ / "ws/arms.yaml").string());
  const Scenario from_bundle =
      parse_scenario(b.document, "bundle", FileAccess::bundle(files), true);
  ASSERT_EQ(from_disk.robot_models.size(), from_bundle.robot_models.size());
  for (const auto& [name, model] : from_disk.robot_models) {
    const auto& other = from_bundle.robot_models.at(name);
    ASSERT_EQ(model->shapes().size(), other->shapes().size());
    bool has_mesh = false;
    for (size_t i = 0; i < model->shapes().size(); ++i) {
      const Shape& s = model->shapes()[i].shape;
      const Shape& t = other->shapes()[i].shape;
      ASSERT_EQ(s.kind, t.kind);
      if (s.kind != ShapeKind::kMesh) continue;
      has_mesh = true;
      ASSERT_TRUE(s.mesh && t.mesh);
      EXPECT_EQ(s.mesh->triangles.size(), t.mesh->triangles.size());
      EXPECT_EQ(t.mesh_file, "meshes/shelf.stl");
    }
    EXPECT_TRUE(has_mesh) << name;
  }
  // Without the mesh in the bundle, the document is refused, naming it.
  files.erase("meshes/shelf.stl");
  try {
    parse_scenario(b.document, "bundle", FileAccess::bundle(files), true);
    ADD_FAILURE() << "a URDF mesh missing from the bundle was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("not among the files shipped"), std::string::npos)
        << e.what();
  }
}

TEST(Identifier, Pattern) {
  for (const char* ok : {"a", "warehouse-a", "agv_1.2", "A-Z_09", "-x"})
    EXPECT_TRUE(is_identifier(ok)) << ok;
  for (const char* bad : {"", ".", "..", ".hidden", "a/b", "a b", "../x", "é", "a\nb"})
    EXPECT_FALSE(is_identifier(bad)) << bad;
  EXPECT_TRUE(is_identifier(std::string(64, 'a')));
  EXPECT_FALSE(is_identifier(std::string(65, 'a')));
  EXPECT_TRUE(identifier_problem("workspace", "../x").has_value());
  EXPECT_FALSE(identifier_problem("team", "", true).has_value());
}

}  // namespace
}  // namespace mrmp::io

namespace mrmp::io {
namespace {

// Found by the scenario fuzzer: a map key that is not a scalar threw
// yaml-cpp's TypedBadConversion out of parse_scenario.
TEST(ScenarioLoaderFuzz, ANonScalarMapKeyIsAScenarioError) {
  for (const char* text : {"{[]}", "workspace: {[a]: 1}\n", "? [x]\n: y\n"}) {
    EXPECT_THROW(parse_scenario(text, "fuzz.yaml", FileAccess::bundle({}), false), ScenarioError)
        << text;
  }
}

}  // namespace
}  // namespace mrmp::io

#include "mrmp/io/plan_json.h"

namespace mrmp::io {
namespace {

// Found by the plan_json fuzzer: an integer of stats beyond its type's range
// was cast from the double it parsed as (undefined behaviour).
TEST(PlanJson, StatsIntegersBeyondTheirRangeAreRefused) {
  const auto base = nlohmann::json::parse(R"({"status":"infeasible","time_step":1,"agents":[]})");
  for (const char* stats : {R"({"conflict_tree_generated": 77777777777777777777})",
                            R"({"roadmap_growths": 4294967296})", R"({"conflict_tree_nodes": 1.5})",
                            R"({"roadmap_vertices": {"a": 1e300}})"}) {
    auto j = base;
    j["stats"] = nlohmann::json::parse(stats);
    EXPECT_THROW(plan_from_json(j), std::runtime_error) << stats;
  }
  auto j = base;
  j["stats"] =
      nlohmann::json::parse(R"({"conflict_tree_nodes": 12, "roadmap_vertices": {"a": 3}})");
  const Plan p = plan_from_json(j);
  EXPECT_EQ(p.stats.conflict_tree_nodes, 12);
  EXPECT_EQ(p.stats.roadmap_vertices.at("a"), 3);
}

}  // namespace
}  // namespace mrmp::io
