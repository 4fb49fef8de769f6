#!/usr/bin/env bash
# Installs every Debian 12 package mrmp needs to build, test and run.
# README.md, .ci/run and deploy/Dockerfile all call this one script.
set -euo pipefail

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

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}"
