// (e) A workspace as the daemon receives it on mrmp/workspace: a name, a
// document and up to 32 shipped files (paths and bytes), through
// mrmp::server::parse_workspace_sample, the daemon's whole intake before it
// saves and serves the workspace (identifier, sizes, paths, revision, the
// document parsed from the shipped files in memory, model names). The
// revision is made to match most of the time, so that the parser is reached.
// Property: it answers (a scenario or a typed error) and throws nothing.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "mrmp/io/workspace_bundle.h"
#include "workspace_intake.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mrmp;
  FuzzedDataProvider in(data, size);
  msg::WorkspaceSpec spec;
  spec.workspace = in.ConsumeRandomLengthString(80);
  const int files = in.ConsumeIntegralInRange<int>(0, 4);
  for (int i = 0; i < files; ++i) {
    msg::WorkspaceFile f;
    // Paths from a few plausible names, or anything.
    static const char* names[] = {"meshes/a.stl",  "a.obj",        "urdf/arm.urdf", "../x",
                                  "/etc/hostname", "meshes/b.dae", "m.ply"};
    f.path = in.ConsumeBool() ? std::string(names[in.ConsumeIntegralInRange<int>(0, 6)])
                              : in.ConsumeRandomLengthString(64);
    f.data = in.ConsumeRandomLengthString(4096);
    spec.files.push_back(std::move(f));
  }
  const bool honest = in.ConsumeIntegralInRange<int>(0, 7) != 0;
  const uint64_t claimed = in.ConsumeIntegral<uint64_t>();
  spec.document = in.ConsumeRemainingBytesAsString();
  std::vector<io::BundleFile> bundle;
  for (const auto& f : spec.files) bundle.push_back(io::BundleFile{f.path, f.data});
  spec.revision = honest ? io::bundle_revision(spec.document, bundle) : claimed;

  server::IntakeLimits limits;
  limits.max_workspace_bytes = 1u << 20;
  limits.files.max_file_bytes = 64u << 10;
  limits.files.max_mesh_triangles = 20000;
  try {
    auto result = server::parse_workspace_sample(spec, limits);
    if (auto* e = std::get_if<server::IntakeError>(&result)) {
      if (e->code.empty()) fuzz::fail("an intake error without a code", e->message);
    } else {
      const Scenario& sc = std::get<Scenario>(result);
      if (sc.workspace.name != spec.workspace) fuzz::fail("served under another name");
    }
  } catch (const std::exception& e) {
    fuzz::fail("parse_workspace_sample threw", e.what());
  }
  return 0;
}
