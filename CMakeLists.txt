cmake_minimum_required(VERSION 3.25)
project(occloop VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OCCLOOP_BUILD_TESTS "Build the gtest targets" ON)
option(OCCLOOP_BUILD_BENCH "Build the Google Benchmark executables" ON)
option(OCCLOOP_WERROR "Treat warnings in project code as errors" OFF)
# NCCL for data-parallel training on GPUs (train-occ --backend nccl): needs a CUDA libtorch built
# with distributed NCCL and NCCL's own header, nccl.h (perception/occnet/CMakeLists.txt).
option(OCCLOOP_NCCL "Data-parallel training over NCCL (a CUDA libtorch)" OFF)
# The sanitizer and fuzzing tree (scripts/sanitize.sh, run by the test command): with clang, the
# core library (every reader of files and configs), its unit tests under AddressSanitizer +
# UndefinedBehaviorSanitizer and the libFuzzer targets of fuzz/; nothing else.
option(OCCLOOP_SANITIZE_CORE "Build core, its tests and the fuzz targets with ASan + UBSan (clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(OccLoopBuildSpeed)
include(OccLoopDependencies)
include(OccLoopTargets)

if(OCCLOOP_SANITIZE_CORE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OCCLOOP_SANITIZE_CORE needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation for libFuzzer everywhere; the fuzzer's main only in fuzz/ targets.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      -fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(core)
  add_subdirectory(sim/report)
  if(OCCLOOP_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
  add_subdirectory(fuzz)
  return()
endif()

# Every include in the project is rooted at the source tree: "core/geometry/transform.hpp".
add_subdirectory(core)
add_subdirectory(perception)
add_subdirectory(planning)
add_subdirectory(sim)
add_subdirectory(apps)

if(OCCLOOP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(python)  # after enable_testing(): its pytest run is a ctest test
if(OCCLOOP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
