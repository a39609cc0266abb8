# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.22)
# C is enabled because FindHDF5 runs a C test compile.
project(tomodem VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(TOMODEM_WERROR "Treat compiler warnings as errors" OFF)
# The DEM module's force and integration loops are scalar floating-point work that AVX2 and FMA
# speed up by about a fifth (bench_dem_speed); turn it off for binaries that must run on an
# older CPU than the one that builds them.
option(TOMODEM_NATIVE "Compile the DEM module for this machine's CPU (-march=native)" ON)
# Tests and benchmarks need GoogleTest; a packager's build (-DBUILD_TESTING=OFF) does not.
# CGAL's config declares BUILD_TESTING OFF ("Build the testing tree."): a cache entry it made,
# not one a user set, is dropped so that the default stays ON.
get_property(build_testing_help CACHE BUILD_TESTING PROPERTY HELPSTRING)
if(build_testing_help STREQUAL "Build the testing tree.")
  unset(BUILD_TESTING CACHE)
endif()
option(BUILD_TESTING "Build the tests and benchmarks (needs GoogleTest)" ON)
# A fuzzing build holds only the readers' modules and the libFuzzer harnesses of tests/fuzz/,
# compiled by clang with ASan and UBSan; the normal tests configure it in build/fuzz/.
option(TOMODEM_FUZZ "Build only the libFuzzer harnesses (clang; see tests/fuzz/)" OFF)

set(TOMODEM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wformat=2 -Wimplicit-fallthrough)
if(TOMODEM_WERROR)
  list(APPEND TOMODEM_WARNINGS -Werror)
endif()

# --- third-party libraries, all from Debian 12 -------------------------------------------------
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)   # before CGAL, whose modules shadow Eigen's config
# The DEM module may be built for the native CPU, the rest for any x86-64, and Eigen's heap and
# stack alignment follow the instruction set (16 bytes with SSE, 32 with AVX, 64 with AVX-512):
# the Eigen code both share (inline templates the linker keeps once) would free with plain
# free() what the other allocated aligned by hand (ASan's bad-free in the checkpoint fuzzer).
# The same bounds for every file: heap blocks aligned to 64 bytes, fixed-size types to 16.
add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=64 EIGEN_MAX_STATIC_ALIGN_BYTES=16)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(fmt REQUIRED)
find_package(CGAL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenVDB REQUIRED)
find_package(TIFF REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(ZLIB REQUIRED)                       # NRRD's gzip encoding
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)                 # header-only: Boost.Math root finding
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
endif()
find_path(TOML11_INCLUDE_DIR toml.hpp REQUIRED)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

add_library(tomodem_hdf5 INTERFACE)
target_include_directories(tomodem_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(tomodem_hdf5 INTERFACE ${HDF5_C_LIBRARIES})
target_compile_definitions(tomodem_hdf5 INTERFACE ${HDF5_C_DEFINITIONS} H5_USE_110_API)
add_library(tomodem_toml INTERFACE)
target_include_directories(tomodem_toml SYSTEM INTERFACE ${TOML11_INCLUDE_DIR})
add_library(tomodem_cli11 INTERFACE)
target_include_directories(tomodem_cli11 SYSTEM INTERFACE ${CLI11_INCLUDE_DIR})

# --- build-time version (git describe) ---------------------------------------------------------
include(cmake/TomodemHelpers.cmake)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(TOMODEM_FUZZ)
  # Every object, the library's included, is instrumented for coverage and checked by the
  # sanitizers; -O1 keeps the reports' stacks readable at most of -O2's speed. Only the modules
  # the harnesses link are built.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fsanitize-ignorelist=${CMAKE_SOURCE_DIR}/tests/fuzz/ubsan_ignorelist.txt
                      -O1 -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(lib ${CMAKE_BINARY_DIR}/lib EXCLUDE_FROM_ALL)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(lib)
add_subdirectory(tools)
include(cmake/TomodemInstall.cmake)
if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()
