cmake_minimum_required(VERSION 3.25)
project(kestrel VERSION 0.1.0 LANGUAGES CXX)

# The board is data: it picks capacities, rates and default parameters (boards/<name>/).
set(KESTREL_BOARD "sitl_x86_64" CACHE STRING "Board directory under boards/")
set(KESTREL_BOARD_DIR "${CMAKE_CURRENT_SOURCE_DIR}/boards/${KESTREL_BOARD}")
if(NOT EXISTS "${KESTREL_BOARD_DIR}/board_config.hpp")
  message(FATAL_ERROR "Unknown board '${KESTREL_BOARD}': ${KESTREL_BOARD_DIR}/board_config.hpp missing")
endif()
include("${KESTREL_BOARD_DIR}/board.cmake")
message(STATUS "Kestrel board: ${KESTREL_BOARD}")

option(KESTREL_BUILD_TESTS "Build unit tests" ON)
option(KESTREL_BUILD_BENCH "Build kestrel_bench" ON)
# The desk side: simulator, HIL host, replay tool, benchmarks and their tests. The cross presets
# turn it off: they build what flies and the tests of what flies.
option(KESTREL_BUILD_SIM "Build the simulator and everything that needs it" ON)
option(KESTREL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# Sources compile in batches (one translation unit per 8 files of a target): parsing Eigen, the
# core's templates and GoogleTest is most of each file's compile time, and CI time is build time.
# Names at file scope must therefore be unique within a target, anonymous namespaces included.
option(KESTREL_UNITY_BUILD "Compile each target's sources in batches" ON)
if(KESTREL_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

find_program(KESTREL_CCACHE ccache)
if(KESTREL_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${KESTREL_CCACHE}")
endif()

# Same inputs give the same outputs: no FMA contraction anywhere, so host and Arm round alike.
add_compile_options(-ffp-contract=off)
# Eigen's malloc checks are compiled into every file so tests can forbid heap use at run time.
add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC= EIGEN_MPL2_ONLY)
# GCC 12 reports false dangling-pointer warnings inside Eigen's fixed-size storage.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
  add_compile_options(-Wno-dangling-pointer)
endif()

if(KESTREL_SANITIZE)
  # vptr checks need RTTI, which core/ is built without.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

# libFuzzer targets (tests/fuzz, docs/fuzzing.md; preset "fuzz"): clang only. Everything gets
# coverage hooks and ASan/UBSan; only the kestrel_fuzz_* executables link libFuzzer's main.
option(KESTREL_FUZZ "Build the libFuzzer executables kestrel_fuzz_* (clang)" OFF)
if(KESTREL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KESTREL_FUZZ needs clang (cmake --preset fuzz)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr
                      -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# libccd through pkg-config: Debian's CMake config hard-codes the host's libm, which breaks cross
# builds; its .pc file reports 2.0 for the 2.1 release.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd>=2.0)
# Platform code only (scenario files, benchmark output): never linked into core.
find_package(nlohmann_json 3.10 REQUIRED)

add_subdirectory(core)
add_subdirectory(hal)
add_subdirectory(platform_linux)

if(KESTREL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
