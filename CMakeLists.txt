cmake_minimum_required(VERSION 3.25)
project(archangel_rt VERSION 0.1.0 DESCRIPTION "Real-time behaviour-based control for globally seen mobile robots" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(ARCHANGEL_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(ARCHANGEL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ARCHANGEL_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ARCHANGEL_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)
set(ARCHANGEL_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined | thread")
option(ARCHANGEL_COVERAGE "Instrument for gcov line coverage (tools/coverage.sh; GCC)" OFF)

# One interface target carries the project's warning policy; only our own targets link it.
add_library(archangel_warnings INTERFACE)
target_compile_options(archangel_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
# GCC 12 reports -Wrestrict on std::string concatenation at -O3, a false positive (GCC PR 105651).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(archangel_warnings INTERFACE -Wno-restrict)
endif()
if(ARCHANGEL_WERROR)
  target_compile_options(archangel_warnings INTERFACE -Werror)
endif()
# Nothing reads errno after a math call; without this std::sqrt is a libm call on the hot path.
# No a*b+c fused into one rounding: a build for a CPU with FMA (-march=native) would otherwise
# decide otherwise than the default build, and a recording from the control PC would not replay bit
# for bit in CI (measured: every golden command stream differed; with this, none does).
add_compile_options(-fno-math-errno -ffp-contract=off)

if(ARCHANGEL_SANITIZE)
  add_compile_options(-fsanitize=${ARCHANGEL_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ARCHANGEL_SANITIZE})
  # GCC 12's flow analysis on sanitizer-instrumented code reports maybe-uninitialized inside
  # libstdc++'s <regex> and <functional> (false positives, not in this project's code).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(archangel_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
  # Under ThreadSanitizer GCC 12 also reports null-dereference inside libstdc++'s std::string, as
  # CLI11's split() (bench_loop.cpp) moves strings into a vector: a false positive, not our code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND ARCHANGEL_SANITIZE MATCHES "thread")
    target_compile_options(archangel_warnings INTERFACE -Wno-null-dereference)
  endif()
endif()
if(ARCHANGEL_COVERAGE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    message(FATAL_ERROR "ARCHANGEL_COVERAGE needs GCC (gcov); use the 'coverage' preset")
  endif()
  # -O1: the lockstep challenge runs stay fast, and lines still map to code. Atomic counters: the
  # threaded tests count every thread's lines.
  add_compile_options(--coverage -O1 -fprofile-update=atomic)
  add_link_options(--coverage)
endif()
if(ARCHANGEL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ARCHANGEL_FUZZ needs clang (libFuzzer); use the 'fuzz' preset")
  endif()
  # Instrument every library for coverage; the fuzz targets add -fsanitize=fuzzer themselves.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  set(ARCHANGEL_BUILD_TESTS OFF)
  set(ARCHANGEL_BUILD_BENCH OFF)
endif()

find_package(Threads REQUIRED)
find_package(EXPAT REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)

enable_testing()

# `cmake --install build/release [--prefix P]`: P/bin/archangel and, beside it, what it runs with in
# the repository's own shape (P/share/archangel/config, .../behaviours, .../systemd), so every
# relative path in the shipped files holds there as it does here (docs/deployment.md).
include(GNUInstallDirs)
set(ARCHANGEL_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/archangel)

add_subdirectory(shm)
add_subdirectory(config)
add_subdirectory(behaviours)
add_subdirectory(rt)
add_subdirectory(drivers)
add_subdirectory(tools)
if(ARCHANGEL_BUILD_TESTS OR ARCHANGEL_FUZZ)
  add_subdirectory(tests)
endif()
if(ARCHANGEL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
