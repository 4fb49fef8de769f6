#!/usr/bin/env bash
# The installed package end to end (CTest install.package):
#  1. `cmake --install` into a fresh prefix puts the programs, the client
#     library with its headers and CMake package, the DDS profiles, the
#     examples and the systemd unit (placeholders filled, `systemd-analyze
#     verify` clean when systemd-analyze exists);
#  2. a project outside the tree builds against it with find_package(mrmp)
#     and mrmp::client;
#  3. the installed mrmpd, on the installed loopback profile and example,
#     plans for that program's robot, which receives a plan ending at its goal;
#  4. CPack makes a .deb holding the same files, with its runtime dependencies.
#   install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$(cd "$1" && pwd)"
source="$(cd "$2" && pwd)"
work="$3"
rm -rf "$work" && mkdir -p "$work"
work="$(cd "$work" && pwd)"
prefix="$work/prefix"

fail() { echo "install_test: FAIL: $*" >&2; exit 1; }

echo "== cmake --install into $prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
for f in bin/mrmp bin/mrmpd include/mrmp/client/clients.h include/mrmp/dds/topics.h \
         include/mrmp/core/plan.h include/mrmp/idl/mrmp.h lib/cmake/mrmp/mrmpConfig.cmake \
         lib/cmake/mrmp/mrmpTargets.cmake share/mrmp/cyclonedds-loopback.xml \
         share/mrmp/cyclonedds-lan.xml share/mrmp/cyclonedds-secure.xml share/mrmp/mrmpd.yaml \
         share/mrmp/examples/demo.yaml lib/systemd/system/mrmpd.service; do
  [ -e "$prefix/$f" ] || fail "$f not installed"
done
unit="$prefix/lib/systemd/system/mrmpd.service"
if grep -n '@[A-Z]*@' "$unit"; then fail "placeholders left in mrmpd.service"; fi
grep -q "^ExecStart=$prefix/bin/mrmpd " "$unit" || fail "ExecStart does not name $prefix/bin/mrmpd"
grep -q "^StateDirectory=mrmp$" "$unit" || fail "no StateDirectory=mrmp"
grep -q "^Restart=on-failure$" "$unit" || fail "no Restart=on-failure"
grep -q "cyclonedds-secure.xml" "$unit" || fail "the unit does not use the secure profile"
if command -v systemd-analyze >/dev/null; then
  # User=mrmp exists only once the .deb's postinst ran: that message alone is expected.
  systemd-analyze verify "$unit" 2>&1 | grep -v -i "user\|group\|^$" | tee "$work/verify.log" || true
  if grep -q . "$work/verify.log"; then fail "systemd-analyze verify: $(cat "$work/verify.log")"; fi
fi

echo "== a project outside the tree: find_package(mrmp), mrmp::client"
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >"$work/consumer-configure.log"
cmake --build "$work/consumer" >"$work/consumer-build.log" || { cat "$work/consumer-build.log"; fail "consumer build"; }

echo "== the installed mrmpd plans for the consumer's robot (loopback DDS)"
export CYCLONEDDS_URI="file://$prefix/share/mrmp/cyclonedds-loopback.xml"
export MRMP_DDS_DOMAIN="${MRMP_DDS_DOMAIN:-$((60 + $$ % 20))}"
export MRMP_DDS_TAG="install-test-$$"
"$prefix/bin/mrmpd" --workspace "$prefix/share/mrmp/examples/demo.yaml" --state-dir "$work/state" \
  --server-id install-test --batch-window 0.2 --log-level warn &
daemon=$!
trap 'kill -TERM $daemon 2>/dev/null || true; wait $daemon 2>/dev/null || true' EXIT
"$prefix/bin/mrmp" health --timeout 20 >/dev/null || fail "installed mrmpd not healthy"
"$work/consumer/consumer_robot" || fail "the consumer got no plan to its goal"

echo "== cpack -G DEB"
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/deb" >"$work/cpack.log" 2>&1) \
  || { tail -20 "$work/cpack.log"; fail "cpack"; }
deb="$(ls "$work"/deb/*.deb | head -1)"
[ -f "$deb" ] || fail "no .deb"
dpkg-deb -c "$deb" >"$work/deb-files.txt"
for f in ./usr/bin/mrmpd ./usr/bin/mrmp ./usr/lib/systemd/system/mrmpd.service ./usr/lib/cmake/mrmp/mrmpConfig.cmake \
         ./usr/share/mrmp/cyclonedds-secure.xml ./usr/include/mrmp/client/clients.h; do
  grep -q " $f\$" "$work/deb-files.txt" || fail "$f not in the .deb"
done
if grep -q "mrmp-bench" "$work/deb-files.txt"; then fail "mrmp-bench is in the .deb"; fi
dpkg-deb -f "$deb" Depends | tee "$work/deb-depends.txt"
if grep -q "libompl" "$work/deb-depends.txt"; then fail "the .deb depends on OMPL"; fi
grep -q "libddsc0debian" "$work/deb-depends.txt" || fail "the .deb does not depend on Cyclone DDS"
dpkg-deb -e "$deb" "$work/deb-control"
[ -x "$work/deb-control/postinst" ] || fail "no postinst in the .deb"
echo "install_test: PASS ($(basename "$deb"), $(wc -l <"$work/deb-files.txt") entries)"
