# Included by the top-level CMakeLists.txt when MRMP_FUZZ is ON, before any
# library is added: every target of the build (mrmp_core, mrmp_io, mrmp_store,
# the generated protobuf and IDL code) is compiled with libFuzzer's coverage
# instrumentation and AddressSanitizer + UndefinedBehaviorSanitizer. Only the
# fuzz targets (tests/fuzz/CMakeLists.txt) link libFuzzer itself.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MRMP_FUZZ needs clang (libFuzzer): configure with "
                      "CC=clang-14 CXX=clang++-14, see tests/fuzz/README.md")
endif()
if(MRMP_SANITIZE OR MRMP_TSAN)
  message(FATAL_ERROR "MRMP_FUZZ brings its own sanitizers: not with MRMP_SANITIZE or MRMP_TSAN")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)
