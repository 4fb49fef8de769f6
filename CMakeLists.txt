cmake_minimum_required(VERSION 3.22)
# C is enabled because idlc generates C for the DDS types.
project(mrmp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(MRMP_WERROR "Treat warnings as errors" OFF)
option(MRMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MRMP_TSAN "Build with ThreadSanitizer (not with MRMP_SANITIZE)" OFF)
option(MRMP_BUILD_TESTS "Build unit tests" ON)
option(MRMP_BUILD_BENCH "Build mrmp-bench (needs OMPL) and the Google Benchmarks" ON)
option(MRMP_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

set(MRMP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-unused-parameter)
if(MRMP_WERROR)
  list(APPEND MRMP_WARNINGS -Werror)
endif()
if(MRMP_SANITIZE)
  # Without use-after-scope instrumentation: with GCC it poisons the stack slot
  # of every Eigen temporary and stops Eigen's small functions from inlining,
  # which made the kinematics behind every collision check
  # (RobotModel::shape_transforms) and so the planner tests 2.5-6x slower than
  # under the rest of ASan + UBSan. Every other ASan and UBSan check stays on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-address-use-after-scope
                      -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MRMP_TSAN)
  if(MRMP_SANITIZE)
    message(FATAL_ERROR "MRMP_TSAN and MRMP_SANITIZE cannot be combined")
  endif()
  # For planner.threads (cbs.h's helper thread); the libraries (FCL, ...) are
  # not instrumented, so only races in mrmp's own code are reported.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(MRMP_FUZZ)
  include(tests/fuzz/instrument.cmake)  # before any library: instruments them all
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(nanoflann REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
# tinyxml, the XML parser urdfdom uses: mrmp_io reads a URDF's joint graph
# with it before urdfdom builds (and, on a cyclic one, leaks) its links.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
find_package(Threads REQUIRED)
find_package(CycloneDDS REQUIRED)
# OMPL is a benchmark baseline only (`mrmp bench prm`): client/bench finds it.

# Third-party headers are SYSTEM so that warnings-as-errors applies to our code only.
add_library(mrmp_thirdparty INTERFACE)
target_link_libraries(mrmp_thirdparty INTERFACE Eigen3::Eigen fcl nanoflann::nanoflann Threads::Threads)

# Before any add_subdirectory, so that ctest sees every directory's tests.
if(MRMP_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(client)
add_subdirectory(server)

if(MRMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer targets (tests/fuzz/README.md).
if(MRMP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
