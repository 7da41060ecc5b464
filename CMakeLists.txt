cmake_minimum_required(VERSION 3.22)
project(stillslam VERSION 0.1.0 LANGUAGES CXX)

# Rebuilds of the same sources in several build folders (release, sanitize) share a cache.
find_program(STILLSLAM_CCACHE ccache)
if(STILLSLAM_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${STILLSLAM_CCACHE})
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Link only the shared libraries a binary uses: OpenCV's imported targets bring opencv_viz (VTK,
# ~85 more libraries) that nothing here calls, and every process (each test, each CLI run) pays
# for loading them: an ASan test executable that needs no image codecs started in 0.43 s with
# them and 0.09 s without.
add_link_options(LINKER:--as-needed)
# LLVM's lld where the compiler takes it (Debian's lld, installed by install_dependencies.sh): it
# links a 100 MB ASan test executable in 1.0 s where GNU ld takes 3.3 s, and a warm build is
# mostly links.
include(CheckLinkerFlag)
check_linker_flag(CXX "-fuse-ld=lld" STILLSLAM_HAVE_LLD)
if(STILLSLAM_HAVE_LLD)
  add_link_options(-fuse-ld=lld)
endif()
# The CLI lands at build/stillslam, as the README promises.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

option(STILLSLAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STILLSLAM_SANITIZE_THREAD
  "Build with ThreadSanitizer: the library, the CLI and only the tests that exercise threads" OFF)
option(STILLSLAM_BUILD_TESTS "Build the test suite" ON)
option(STILLSLAM_BUILD_BENCH "Build the benchmarks" ON)
# Which labels' test executables are built: the sanitizer build runs only the unit tests and the
# test command's release build only the integration tests, so neither compiles the other's.
set(STILLSLAM_TEST_LABELS "unit;integration" CACHE STRING
  "Build the test executables of these ctest labels (unit, integration)")
option(STILLSLAM_FUZZ "Build only the libFuzzer targets of the input parsers (clang; fuzz/)" OFF)

include(cmake/StillslamWarnings.cmake)
include(cmake/StillslamDependencies.cmake)
include(cmake/StillslamUnityBuild.cmake)

# The fuzz flavour builds the parsers' sources and the fuzz targets, nothing else: the whole
# library under clang with three sanitizers would take most of an hour on 2 cores.
if(STILLSLAM_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

add_subdirectory(src/stillslam)
add_subdirectory(apps/stillslam)

# Where ../shared, the fixtures and the CLI are, for the tests and the benchmarks.
if(STILLSLAM_BUILD_TESTS OR STILLSLAM_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(STILLSLAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STILLSLAM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
