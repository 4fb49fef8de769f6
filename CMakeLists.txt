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
  # which slows the kinematics behind every collision check
  # (RobotModel::shape_transforms), and so the planner tests, far more than
  # the rest of ASan + UBSan. Every other ASan and UBSan check stays on.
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

# Installation (`cmake --install`): the programs, the client library with its
# headers and a CMake package (find_package(mrmp), then mrmp::client), the DDS
# profiles, the examples and the systemd unit. CPack makes a .deb of it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(MRMP_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/mrmp)
set(MRMP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/mrmp)
install(TARGETS mrmp_client mrmp_dds mrmp_core mrmp_msg mrmp_thirdparty EXPORT mrmpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(EXPORT mrmpTargets NAMESPACE mrmp:: DESTINATION ${MRMP_INSTALL_CMAKEDIR} COMPONENT dev)
configure_package_config_file(deploy/cmake/mrmpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mrmpConfig.cmake
  INSTALL_DESTINATION ${MRMP_INSTALL_CMAKEDIR} PATH_VARS MRMP_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mrmpConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mrmpConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/mrmpConfigVersion.cmake DESTINATION ${MRMP_INSTALL_CMAKEDIR}
  COMPONENT dev)
install(FILES deploy/cyclonedds-loopback.xml deploy/cyclonedds-lan.xml
  deploy/cyclonedds-secure.xml deploy/mrmpd.yaml deploy/mrmpd.env DESTINATION ${MRMP_INSTALL_DATADIR})
install(FILES README.md docs/design.md docs/formats.md server/README.md
  DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(PROGRAMS deploy/security/make-identities.sh DESTINATION ${MRMP_INSTALL_DATADIR}/security)
install(FILES deploy/security/README.md DESTINATION ${MRMP_INSTALL_DATADIR}/security)
install(DIRECTORY examples/ DESTINATION ${MRMP_INSTALL_DATADIR}/examples)
# The unit goes where systemd looks for a package's units (/lib/systemd/system
# with the /usr prefix of the .deb).
set(MRMP_SYSTEMD_UNITDIR "lib/systemd/system" CACHE STRING "where mrmpd.service is installed")
install(CODE "
  set(BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
  set(DATADIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}\")
  configure_file(\"${CMAKE_CURRENT_SOURCE_DIR}/deploy/mrmpd.service\"
    \"${CMAKE_CURRENT_BINARY_DIR}/mrmpd.service\" @ONLY)")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mrmpd.service DESTINATION ${MRMP_SYSTEMD_UNITDIR})

set(CPACK_PACKAGE_NAME mrmp)
set(CPACK_PACKAGE_VENDOR "mrmp")
set(CPACK_PACKAGE_CONTACT "mrmp maintainers <mrmp@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Multi-robot motion planning daemon (CBS-MP) on Cyclone DDS")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The runtime libraries' packages, from the binaries (dpkg-shlibdeps).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# mrmp-bench (and so OMPL) stays out of the package: a fleet runs the product.
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_GROUPING ALL_COMPONENTS_IN_ONE)
set(CPACK_COMPONENTS_ALL Unspecified dev)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${CMAKE_CURRENT_SOURCE_DIR}/deploy/debian/postinst ${CMAKE_CURRENT_SOURCE_DIR}/deploy/debian/prerm
  ${CMAKE_CURRENT_SOURCE_DIR}/deploy/debian/postrm)
include(CPack)
