cmake_minimum_required(VERSION 3.25)
project(sylva VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SYLVA_BUILD_TESTS "Build the test suites" ON)
option(SYLVA_WERROR "Treat warnings as errors" OFF)
option(SYLVA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SYLVA_FUZZ "Build the libFuzzer targets too (clang; with SYLVA_SANITIZE, the sanitizer tree)" OFF)
option(SYLVA_REQUIRE_TOOLS "A test that finds a tool it needs missing fails instead of skipping" OFF)
set(SYLVA_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs in the test suite")
if(SYLVA_SANITIZE OR SYLVA_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SylvaWarnings)
include(SylvaEmbed)
include(SylvaShaders)

# System libraries, all from Debian 12 packages (deploy/packages-build.txt).
find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(assimp REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

# Where the shipped assets live; the binaries fall back to it when no --assets is given.
set(SYLVA_ASSETS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets" CACHE PATH "Default asset folder")

add_subdirectory(renderer)
add_subdirectory(tools/elementgen)
add_subdirectory(tools/barkgen)
add_subdirectory(tools/foliagegen)
add_subdirectory(server)

if(SYLVA_FUZZ)
  # One clang tree serves ASan + UBSan and fuzzing: the libraries the fuzz targets reach
  # (the scene, job, species and element parsers and validators) carry libFuzzer's coverage
  # instrumentation; the rest, and the test suites linked from the same objects, do not need it.
  foreach(fuzzed sylva_model sylva_scene sylva_api sylva_batch)
    target_compile_options(${fuzzed} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

if(SYLVA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
