#!/usr/bin/env bash
# Regenerates the committed seed corpora of tests/fuzz/corpus (README.md, "Seeds"):
# scenario/ from examples/ and tests/data (without '/', which the scenario
# target rejects: mesh and URDF names become bare names that do not resolve),
# snapshot/, plan_memo/ and plan_json/ from mrmp_fuzz_make_seeds.
# Usage: tests/fuzz/update_seeds.sh [BUILD_DIR]   (default build-fuzz)
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build-fuzz}"
corpus=tests/fuzz/corpus
cmake --build "$build" -j2 --target mrmp_fuzz_make_seeds
rm -rf "$corpus"/{scenario,snapshot,plan_memo,plan_json}
mkdir -p "$corpus/scenario"
for f in examples/*.yaml tests/data/*.yaml; do
  name=$(basename "$f" .yaml)
  tr -d '\\' < "$f" | sed -e 's#meshes/##; s#urdf/##' | tr -d '/' > "$corpus/scenario/$name.yaml"
  # Without the mesh obstacles, so that the rest of the document is read too.
  if grep -q 'shape: mesh' "$corpus/scenario/$name.yaml"; then
    grep -v 'shape: mesh' "$corpus/scenario/$name.yaml" > "$corpus/scenario/$name-no-mesh.yaml"
  fi
done
# The targets' own scenario (tests/fuzz/fuzz_util.h), as a workspace document too.
sed -n '/^inline constexpr const char\* kScenarioYaml = R"(/,/^)";/p' tests/fuzz/fuzz_util.h |
  sed '1d;$d' > "$corpus/scenario/fuzz-cell.yaml"
sed '/^agents:/,/^planner:/{/^planner:/!d}' "$corpus/scenario/fuzz-cell.yaml" > "$corpus/scenario/fuzz-cell-workspace.yaml"
ASAN_OPTIONS=detect_leaks=0 "$build/tests/fuzz/mrmp_fuzz_make_seeds" "$corpus" > /dev/null
du -sh "$corpus"
