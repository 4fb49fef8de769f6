#!/usr/bin/env bash
# The container image and the compose fleet end to end, with Debian's podman
# and podman-compose (as root):
#  1. makes the debian:bookworm-slim base with debootstrap when it is absent
#     (no registry is reachable), builds deploy/Dockerfile and prints the time;
#  2. runs deploy/compose.yaml with host networking and the loopback DDS
#     profile: mrmpd, three robots waiting for their plans, an operator that
#     plans the demo team through the daemon and validates the plan;
#  3. validates the plan again outside the containers (build/client/mrmp) and
#     checks that each robot received its path of that plan;
#  4. checks the HEALTHCHECK: healthy while mrmpd runs, unhealthy once the
#     daemon is stopped (SIGSTOP: its liveliness lease runs out), healthy
#     again after SIGCONT.
#   tests/container/run.sh [BUILD_DIR]      (BUILD_DIR: for mrmp validate)
# Needs: podman podman-compose debootstrap runc (apt-get).
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build}"
work="$(mktemp -d /var/tmp/mrmp-container.XXXXXX)"
project="mrmpct$$"
# This machine refuses raised limits, and crun fails on its cgroup layout.
cat >"$work/containers.conf" <<CONF
[containers]
default_ulimits = ["nofile=4096:4096", "nproc=4096:4096"]
[engine]
runtime = "runc"
CONF
export CONTAINERS_CONF="$work/containers.conf"
fail() { echo "container test: FAIL: $*" >&2; exit 1; }
compose() {
  podman-compose --podman-path "$PWD/tests/container/podman-host-net.sh" -p "$project" \
    -f deploy/compose.yaml "$@"
}
cleanup() {
  compose down -v >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT

# MRMP_SKIP_IMAGE_BUILD=1: use the mrmp:test image already built.
if [ "${MRMP_SKIP_IMAGE_BUILD:-0}" = 1 ]; then
  podman image exists mrmp:test || fail "MRMP_SKIP_IMAGE_BUILD=1 but no mrmp:test image"
elif ! podman image exists localhost/debian:bookworm-slim; then
  echo "== base image: debootstrap --variant=minbase bookworm"
  start=$(date +%s)
  debootstrap --variant=minbase bookworm "$work/base" >"$work/debootstrap.log"
  tar -C "$work/base" -c . | podman import - debian:bookworm-slim >/dev/null
  rm -rf "$work/base"
  echo "   base image in $(($(date +%s) - start)) s"
fi

if [ "${MRMP_SKIP_IMAGE_BUILD:-0}" != 1 ]; then
  echo "== podman build -f deploy/Dockerfile"
  start=$(date +%s)
  # The imported base is localhost/debian: a short name would ask a registry.
  podman build --format docker --network host --build-arg BASE=localhost/debian:bookworm-slim \
    -f deploy/Dockerfile -t mrmp:test . >"$work/build.log" 2>&1 \
    || { tail -30 "$work/build.log"; fail "image build"; }
  echo "   image built in $(($(date +%s) - start)) s ($(podman image inspect mrmp:test --format '{{.Size}}') bytes)"
fi

export MRMP_IMAGE=mrmp:test MRMP_SERVER_ID="mrmpd-$project"
export CYCLONEDDS_URI=file:///usr/local/share/mrmp/cyclonedds-loopback.xml
export MRMP_DDS_DOMAIN="${MRMP_DDS_DOMAIN:-$((200 + $$ % 30))}" MRMP_DDS_TAG="$project"
export MRMP_OUT="$work/out"
mkdir -p "$MRMP_OUT" && chmod 777 "$MRMP_OUT"

echo "== compose: mrmpd, three robots, the operator"
compose up -d >"$work/compose.log" 2>&1 \
  || { cat "$work/compose.log"; fail "compose up"; }
daemon="${project}_mrmpd_1"
rc=$(podman wait "${project}_operator_1")
podman logs "${project}_operator_1" >"$work/operator.log" 2>&1 || true
[ "$rc" = 0 ] || { cat "$work/operator.log"; podman logs "$daemon" | tail -20; fail "operator exit $rc"; }
for r in shuttle-1 agv-1 drone-1; do
  rc=$(podman wait "${project}_robot-${r}_1")
  [ "$rc" = 0 ] || { podman logs "${project}_robot-${r}_1" | tail; fail "robot $r exit $rc"; }
done
"$build/client/mrmp" validate examples/demo.yaml "$MRMP_OUT/demo.plan.json" \
  || fail "the plan made through the fleet does not validate"
python3 - "$MRMP_OUT" <<'PY' || fail "a robot's plan differs from the team plan"
import json, sys
out = sys.argv[1]
team = {a["id"]: a["waypoints"] for a in json.load(open(f"{out}/demo.plan.json"))["agents"]}
for r in ("shuttle-1", "agv-1", "drone-1"):
    mine = json.load(open(f"{out}/{r}.plan.json"))["agents"]
    assert len(mine) == 1 and mine[0]["id"] == r, r
    assert mine[0]["waypoints"] == team[r], r
    print(f"   {r}: {len(team[r])} waypoints, the team plan's")
PY

echo "== HEALTHCHECK"
healthy() { podman healthcheck run "$daemon" >/dev/null 2>&1; }
healthy || fail "unhealthy while mrmpd runs"
echo "   healthy while mrmpd runs"
podman kill --signal STOP "$daemon" >/dev/null
sleep 4
if healthy; then fail "healthy although mrmpd is stopped"; fi
echo "   unhealthy once mrmpd is stopped"
podman kill --signal CONT "$daemon" >/dev/null
ok=0
for _ in 1 2 3 4 5 6 7 8 9 10; do
  if healthy; then ok=1; break; fi
  sleep 1
done
[ "$ok" = 1 ] || fail "not healthy again after SIGCONT"
echo "   healthy again after SIGCONT"
echo "container test: PASS"
