#!/usr/bin/env bash
# Installs every Debian 12 package mrmp needs to build, test and run.
# README.md, .ci/run and deploy/Dockerfile all call this one script.
#   install-deps.sh            everything: build, tests, benchmarks, fuzzing
#   install-deps.sh --build    what a Release build of mrmp and mrmpd needs
#                              (no tests, no benchmarks): the image's build stage
#   install-deps.sh --runtime  only the shared libraries mrmp and mrmpd run
#                              with: the image's runtime stage
set -euo pipefail
mode="${1:-all}"

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config clang-format
  # fuzzing (tests/fuzz): clang with libFuzzer and the sanitizer runtimes
  clang-14 libclang-rt-14-dev
  # planning core
  libeigen3-dev libfcl-dev libccd-dev libnanoflann-dev
  # robot descriptions and meshes
  liburdfdom-dev liburdfdom-headers-dev libtinyxml-dev libassimp-dev
  # formats, CLI, logging
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  # storage and transport; openssl makes the DDS Security identities
  libprotobuf-dev protobuf-compiler cyclonedds-dev cyclonedds-tools openssl
  # tests and benchmarks
  libgtest-dev libgmock-dev librapidcheck-dev libbenchmark-dev
  # benchmark baselines and plots: OMPL's PRM, matplotlib, and OMPL's
  # ompl_benchmark_statistics, which the tests run on `mrmp bench paper`'s logs
  libompl-dev python3-matplotlib ompl-demos
)

# Build of the product alone (MRMP_BUILD_TESTS=OFF, MRMP_BUILD_BENCH=OFF).
build_packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libfcl-dev libccd-dev libnanoflann-dev
  liburdfdom-dev liburdfdom-headers-dev libtinyxml-dev libassimp-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libprotobuf-dev protobuf-compiler cyclonedds-dev cyclonedds-tools
)

# What the two programs load at run time (dpkg -S of their ldd), and openssl
# for deploy/security/make-identities.sh.
runtime_packages=(
  libddsc0debian libfcl0.7 libccd2 libassimp5 liburdfdom-model3.0 libtinyxml2.6.2v5
  libyaml-cpp0.7 libspdlog1.10 libfmt9 libprotobuf32 libssl3 libstdc++6 openssl
)

case "$mode" in
  all) ;;
  --build) packages=("${build_packages[@]}") ;;
  --runtime) packages=("${runtime_packages[@]}") ;;
  *) echo "install-deps.sh: unknown mode $mode (--build or --runtime)" >&2; exit 2 ;;
esac

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}"
