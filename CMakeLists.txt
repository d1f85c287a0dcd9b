cmake_minimum_required(VERSION 3.25)
project(tsp VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Target state estimation and prediction, offline")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TSP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TSP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TSP_FUZZ "Build only the libFuzzer targets and the libraries they read with (clang)" OFF)

# Sanitizers for every tsp target (scripts/sanitize): a -fsanitize= list such
# as address,undefined, empty for none. Every finding aborts instead of
# printing and going on (recover=all: GCC's "undefined" leaves out
# float-cast-overflow), so a test that meets one fails. Debian's libraries
# are not instrumented; a sanitized build is for tests, so no benchmarks.
set(TSP_SANITIZE "" CACHE STRING "Sanitizers for every tsp target, e.g. address,undefined (empty: none)")
if(TSP_SANITIZE)
  add_compile_options(-fsanitize=${TSP_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TSP_SANITIZE})
  if(TSP_BUILD_BENCHMARKS)
    message(STATUS "TSP_SANITIZE=${TSP_SANITIZE}: benchmarks off")
    set(TSP_BUILD_BENCHMARKS OFF CACHE BOOL "Build the Google Benchmark programs" FORCE)
  endif()
endif()

# Every dependency comes from a Debian package (scripts/setup installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# Camera calibrations (lib/vision/camera.cpp): YAML and JSON, and XML.
find_package(yaml-cpp 0.7 REQUIRED)
find_package(tinyxml2 9 REQUIRED)
# Only the vision target (tsp-ingest, tsp-simulate --video) links OpenCV.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio calib3d video)
find_package(Ceres 2.1 REQUIRED)  # tuning (lib/tuning) and the Jet tests
# Latitude and longitude to local east-north-up (lib/io/geodetic.cpp);
# Debian's libgeographiclib-dev ships a pkg-config file, not a CMake package.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GeographicLib REQUIRED IMPORTED_TARGET geographiclib)
if(TSP_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(TSP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Warnings on and clean, for our own targets only.
add_library(tsp_warnings INTERFACE)
target_compile_options(tsp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                              -Wnon-virtual-dtor -Wconversion-null)

if(TSP_FUZZ)
  # tests/fuzz adds lib itself, under the sanitizers; no apps, no tests.
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(lib)
add_subdirectory(apps)
if(TSP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
