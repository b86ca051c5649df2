cmake_minimum_required(VERSION 3.25)
project(rayrobust VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The verifier's static libraries go into a shared one users link (src/rayrobust/judge).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

option(RAYROBUST_WERROR "Treat warnings as errors" OFF)
option(RAYROBUST_TESTS "Build the test suite" ON)
option(RAYROBUST_CLIENTS "Build the plugins that judge Embree, Bullet and ODE (clients/)" ON)
option(RAYROBUST_LIBFUZZER "Build fuzz targets against libFuzzer (clang only)" OFF)
# How the libFuzzer targets are linked: OSS-Fuzz's $LIB_FUZZING_ENGINE (.clusterfuzzlite/build.sh).
set(RAYROBUST_FUZZING_ENGINE "-fsanitize=fuzzer" CACHE STRING
    "Link flags of the fuzz targets' engine (OSS-Fuzz's LIB_FUZZING_ENGINE)")
# Only the fuzz targets and the libraries they link (oracles, verifier, report): no CLI,
# plugins, clients, tests, benchmarks or install, so none of their packages either. The
# OSS-Fuzz build (.clusterfuzzlite/build.sh) and its test use it.
option(RAYROBUST_FUZZ_ONLY "Build only the fuzz targets and the libraries they need" OFF)
if(RAYROBUST_FUZZ_ONLY)
  set(RAYROBUST_TESTS OFF CACHE BOOL "" FORCE)
  set(RAYROBUST_CLIENTS OFF CACHE BOOL "" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(FloatingPointModel)  # rayrobust::fp_model, the kernels' floating-point contract
include(Warnings)            # rayrobust::warnings

find_package(CGAL REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)
pkg_check_modules(GMP REQUIRED IMPORTED_TARGET gmp)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
find_package(nlohmann_json 3 REQUIRED)
if(NOT RAYROBUST_FUZZ_ONLY)
  find_package(CLI11 REQUIRED)
endif()
find_package(Threads REQUIRED)
include(Families)   # the one list of families
include(BuildInfo)  # rayrobust_build_info.hpp: compiler, flags, versions, git commit (after the packages)

if(RAYROBUST_TESTS)
  enable_testing()  # before fuzz/, which registers its corpus replays
endif()

add_subdirectory(src)
add_subdirectory(src/rayrobust/fma)
add_subdirectory(oracle)
add_subdirectory(src/rayrobust/verify)
add_subdirectory(src/rayrobust/report)
add_subdirectory(fuzz)
if(RAYROBUST_FUZZ_ONLY)
  return()
endif()
add_subdirectory(src/rayrobust/plugin)
add_subdirectory(src/rayrobust/judge)
add_subdirectory(src/cli)
if(RAYROBUST_CLIENTS)
  add_subdirectory(clients)
endif()
if(RAYROBUST_TESTS)
  add_subdirectory(tests)
endif()
add_subdirectory(reports)
add_subdirectory(bench)  # Google Benchmark; never run by the tests
include(Install)  # cmake --install: the CLI, headers, rayrobust::verify, the package
