// Where the files a workspace document names (meshes, URDFs and the meshes a
// URDF names) may come from, and how large they may be.
//
//   unconfined: any path, relative to the document's folder or absolute (a
//               user's own files, e.g. `mrmp plan --local`);
//   confined:   only files under the document's folder and the operator's
//               extra roots, symbolic links resolved (the daemon's workspace
//               files from disk);
//   bundle:     only the files shipped with the document, in memory; nothing
//               is opened on disk (a workspace received over DDS).
//
// Every file is read whole into memory, after its size is checked, and parsed
// from there, so no parser (assimp, urdfdom) opens a path of its own.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mrmp/core/input_checks.h"

namespace mrmp::io {

// How much a document and the files it names may ask of the reader; each is
// checked before the work it bounds, and named with its value when it refuses
// (docs/formats.md, "Limits").
struct FileLimits {
  size_t max_file_bytes = 16u << 20;      // a mesh or a URDF
  size_t max_mesh_triangles = 2000000;    // one mesh, after triangulation
  size_t max_scenario_bytes = 16u << 20;  // a scenario or workspace document read from disk
  size_t max_plan_bytes = 16u << 20;      // a plan file
  // All mesh shapes of one document together, each use of a file counted:
  // what the collision checker builds bounding-volume trees for.
  size_t max_document_triangles = 8000000;
  size_t max_urdf_joints = 1000;  // <joint> elements of a URDF document, fixed ones included
  size_t max_urdf_links = 1000;   // <link> elements of a URDF document
};

// Caps on what a document describes (docs/formats.md, "Limits").
constexpr size_t kMaxYamlDepth = 32;      // nesting of mappings and sequences
constexpr size_t kMaxYamlNodes = 500000;  // nodes of a document, its aliases expanded
constexpr size_t kMaxObstacles = 20000;   // workspace.obstacles
constexpr size_t kMaxRobotModels = 1000;  // robot_models
constexpr size_t kMaxAgents = 10000;      // agents
constexpr size_t kMaxChainJoints = 64;    // moving joints of one serial chain
// |coordinate|, length and angle in a document, and every mesh vertex once
// scaled and placed: the core's own bound (mrmp::kMaxCoordinate, kMaxAngle,
// core/input_checks.h); planner.time_step and a plan's time_step: the
// planner's own floor (mrmp::kMinTimeStep), so that no file asks for what it
// refuses. One value each, in core.
constexpr const char* kMaxCoordinateText = "1e6 m";
static_assert(kMaxCoordinate == 1e6, "kMaxCoordinateText names the core's value");
constexpr const char* kMinTimeStepText = "1e-3 s";
static_assert(kMinTimeStep == 1e-3, "kMinTimeStepText names the core's value");
constexpr size_t kMaxJsonDepth = 32;                    // nesting of a plan's objects and arrays
constexpr size_t kMaxPlanAgents = 10000;                // a plan's agents
constexpr size_t kMaxPlanWaypoints = 1000000;           // a plan's waypoints, all agents together
constexpr double kMaxPlanHorizonSteps = kMaxPlanSteps;  // |t| / time_step: the planner's cap
constexpr size_t kMaxConfigurationSize = 64;            // numbers in one q

// The bytes of the regular file `path`, reading at most max_bytes + 1 of
// them. Throws std::runtime_error, before any read, naming the path: "file
// not found: P", "P is a directory (a character device, a block device, a
// FIFO, a socket), not a regular file", "file P is N bytes, over the limit of
// M".
std::string read_regular_file(const std::string& path, size_t max_bytes);

// The mesh formats a robot description uses; any other extension is refused.
bool mesh_format_allowed(const std::string& path);
constexpr const char* kMeshFormats = "STL, OBJ, DAE or PLY";

class FileAccess {
 public:
  static FileAccess unconfined(const std::string& base_dir, FileLimits limits = {});
  static FileAccess confined(const std::string& root, std::vector<std::string> extra_roots = {},
                             FileLimits limits = {});
  static FileAccess bundle(std::map<std::string, std::string> files, FileLimits limits = {});

  // The file that `name`, written in the file `from` (a key this returned, or
  // "" for the document itself), refers to, as a key for read(). Throws
  // std::runtime_error saying why it may not be used (absolute, climbs out,
  // outside the allowed folders, not shipped, a URI).
  std::string resolve(const std::string& from, const std::string& name) const;
  // The bytes of a resolved file; throws std::runtime_error if it is missing
  // or larger than the limit.
  std::string read(const std::string& key) const;
  const FileLimits& limits() const { return limits_; }

 private:
  enum class Mode { kUnconfined, kConfined, kBundle };
  Mode mode_ = Mode::kUnconfined;
  std::string base_;                                                 // absolute (disk modes)
  std::vector<std::string> roots_;                                   // canonical (confined)
  std::shared_ptr<const std::map<std::string, std::string>> files_;  // bundle
  FileLimits limits_;
};

}  // namespace mrmp::io
