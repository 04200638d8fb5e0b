cmake_minimum_required(VERSION 3.25)
project(handsplatter VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set_property(GLOBAL PROPERTY GLOBAL_DEPENDS_NO_CYCLES ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# A portable instruction set by default: a binary built on a new login node must run on a
# cluster's older compute nodes and on a clinic's laptop (x86-64-v2: SSE4.2 and POPCNT, every
# x86-64 CPU since 2009 but the oldest Atoms). HS_NATIVE=ON builds for this machine's own CPU;
# BENCHMARKS.md ("Portable or native") measures what that buys.
option(HS_NATIVE "Optimise for this machine's CPU (-march=native) instead of HS_MARCH" OFF)
set(HS_MARCH "x86-64-v2" CACHE STRING "The -march of a portable build (x86-64, x86-64-v2, x86-64-v3, ...)")
option(HS_WERROR "Warnings from the project's own code fail the build (scripts/test.sh sets it)" OFF)
option(HS_BUILD_TESTS "Build the unit tests" ON)
option(HS_BUILD_BENCH "Build the benchmarks" ON)
# libtorch trains the landmark network's tail (src/handsplatter/finetune, apps/train); handsplatter
# never links it. Off, or without Debian's libtorch-dev, the training tools are left out.
option(HS_BUILD_FINETUNE "Build the landmark network's fine-tuning (needs libtorch-dev)" ON)
set(HS_ONLY_MODULES "" CACHE STRING "Build only these modules (e.g. core;io), without the CLI and benchmarks: for working on a few modules")
option(HS_FUZZ_BUILD "The clang AddressSanitizer + UBSan tree: the libFuzzer targets (ctest label fuzz) and the unit tests but the integration ones (label sanitize)" OFF)
option(HS_TSAN_BUILD "The clang ThreadSanitizer tree: the tests of the parallel parts (ctest label tsan)" OFF)

# Several sources of a target compiled as one: Eigen's, OpenCV's and Ceres' headers are parsed
# once a batch instead of once a file, which is most of a clean build's time (BENCHMARKS.md, the
# test suite). Names private to a file must then be unique within its target.
option(HS_UNITY_BUILD "Unity build (batches of sources per target)" ON)
set(CMAKE_UNITY_BUILD ${HS_UNITY_BUILD})

find_program(HS_CCACHE ccache)
if(HS_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${HS_CCACHE})
endif()

# -Wno-unused-parameter: overrides and callbacks keep their parameters' names as documentation
# where an implementation has no use for one.
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports std::string concatenation in its own headers as overlapping memcpy.
  add_compile_options(-Wno-restrict)
endif()
if(HS_WERROR)
  add_compile_options(-Werror)
endif()
if(HS_NATIVE)
  add_compile_options(-march=native)
  # What `--version` prints: the CPU the compiler resolved "native" to.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -Q --help=target
    OUTPUT_VARIABLE hs_target_help ERROR_QUIET)
  string(REGEX MATCH "-march=[ \t]+([^ \t\n]+)" hs_unused "${hs_target_help}")
  set(HS_TARGET_ISA "native (${CMAKE_MATCH_1})")
else()
  add_compile_options(-march=${HS_MARCH})
  set(HS_TARGET_ISA "${HS_MARCH}")
endif()

set(HS_DEFAULT_ASSET_DIR "${CMAKE_SOURCE_DIR}/assets" CACHE PATH "Where scripts/setup.sh puts the models and meshes")

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# `handsplatter serve` (src/handsplatter/server): Debian's SQLite, libsodium and cpp-httplib,
# which ship pkg-config files rather than CMake packages.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HsSqlite REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(HsSodium REQUIRED IMPORTED_TARGET libsodium)
pkg_check_modules(HsHttplib REQUIRED IMPORTED_TARGET cpp-httplib)
if(HS_BUILD_FINETUNE AND NOT HS_FUZZ_BUILD AND NOT HS_TSAN_BUILD)
  find_package(Torch QUIET)
  if(NOT Torch_FOUND)
    message(STATUS "libtorch not found: the landmark fine-tuning (HS_BUILD_FINETUNE) is left out")
    set(HS_BUILD_FINETUNE OFF)
  endif()
else()
  set(HS_BUILD_FINETUNE OFF)
endif()
if(HS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(HS_BUILD_BENCH AND NOT HS_FUZZ_BUILD AND NOT HS_TSAN_BUILD)
  find_package(benchmark REQUIRED)
endif()

if(HS_FUZZ_BUILD OR HS_TSAN_BUILD)
  # Reports need file and line, not variables: line tables alone (after the build type's -g)
  # make the objects about five times smaller and the heaviest files compile a fifth faster.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HS_FUZZ_BUILD and HS_TSAN_BUILD need clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  if(HS_FUZZ_BUILD AND HS_TSAN_BUILD)
    message(FATAL_ERROR "HS_FUZZ_BUILD and HS_TSAN_BUILD are separate trees (ASan and TSan cannot share a binary)")
  endif()
endif()
if(HS_FUZZ_BUILD)
  # Coverage and sanitizers on every library a fuzzer or test links, so findings point into our
  # code. Any UB report fails the run (no recovery).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
  add_custom_target(hs_fuzzers)
  add_custom_target(hs_sanitized_tests)
endif()
if(HS_TSAN_BUILD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=thread)
  add_custom_target(hs_tsan_tests)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(HsHelpers)

add_subdirectory(src/handsplatter)
if(HS_ONLY_MODULES)
  return()
endif()
add_subdirectory(apps/handsplatter)
if(NOT HS_FUZZ_BUILD AND NOT HS_TSAN_BUILD)
  add_subdirectory(apps/train)
endif()
if(HS_BUILD_BENCH AND NOT HS_FUZZ_BUILD AND NOT HS_TSAN_BUILD)
  add_subdirectory(bench)
endif()
