#!/usr/bin/env bash
# The end-to-end demo (README.md): starts mrmpd on loopback DDS with the
# bundled workspace, plans the demo team through it with the CLI, validates
# the plan, prints the summary and stops the daemon.
#   BUILD=build (default)  the CMake build directory
#   MRMP_DDS_DOMAIN        DDS domain id (default: a free-ish one from the PID)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD:-build}"
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds-loopback.xml"
export MRMP_DDS_DOMAIN="${MRMP_DDS_DOMAIN:-$((100 + $$ % 100))}"
export MRMP_DDS_TAG="${MRMP_DDS_TAG:-demo-$$}"
state="$(mktemp -d)"
"$build/server/mrmpd" --workspace examples/demo.yaml --state-dir "$state" --log-level warn &
daemon=$!
trap 'kill -TERM $daemon 2>/dev/null || true; wait $daemon 2>/dev/null || true; rm -rf "$state"' EXIT
"$build/client/mrmp" health --timeout 10 >/dev/null
"$build/client/mrmp" plan examples/demo.yaml --out demo.plan.json
"$build/client/mrmp" validate examples/demo.yaml demo.plan.json
