cmake_minimum_required(VERSION 3.25)
project(irslam VERSION 0.1.0 LANGUAGES C CXX)

# irslam: a physics-grounded simulation testbed for Scenario Based SLAM with two IR range
# finders. Module targets and their allowed dependencies (SPEC §2):
#   irslam::core    header-only value types, no dependency
#   irslam::worlds  core, nlohmann-json, Boost.Geometry
#   irslam::engine  worlds, Box2D
#   irslam::slam    core, Eigen — never Box2D, JSON or OpenGL
#   irslam::render  worlds, OSMesa, stb
#   apps/irslam     wires engine → slam → render, owns files and flags

option(IRSLAM_BUILD_TESTS "Build the gtest suite" ON)
option(IRSLAM_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(IRSLAM_BUILD_EXAMPLES "Build the examples" ON)

# Sanitizers for every target of the build (make test-sanitize: address,undefined) and the
# libFuzzer targets of fuzz/ (make fuzz, clang only).
set(IRSLAM_SANITIZE "" CACHE STRING "Sanitizers for the whole build, e.g. address,undefined")
option(IRSLAM_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# RelWithDebInfo keeps assert() on (STYLE §10: asserts stay on in Debug and RelWithDebInfo);
# CMake's default flags for it define NDEBUG.
string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
string(REPLACE "-DNDEBUG" "" CMAKE_C_FLAGS_RELWITHDEBINFO "${CMAKE_C_FLAGS_RELWITHDEBINFO}")
if(IRSLAM_SANITIZE)
  add_compile_options(-fsanitize=${IRSLAM_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${IRSLAM_SANITIZE})
endif()
if(IRSLAM_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(IrslamWarnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(box2d REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256 of world files (apps/file_hash.h)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_path(STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)

add_subdirectory(core)
add_subdirectory(worlds)
add_subdirectory(engine)
add_subdirectory(slam)
add_subdirectory(render)
add_subdirectory(apps)

# `cmake --install`: headers, libraries, the program and a CMake package (find_package(irslam)).
include(IrslamInstall)

if(IRSLAM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(IRSLAM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(IRSLAM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(IRSLAM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
