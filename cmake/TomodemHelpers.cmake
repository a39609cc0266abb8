# SPDX-License-Identifier: GPL-3.0-or-later
# Helpers that give every module, tool, test and benchmark the same shape.
include(GNUInstallDirs)

# The version: the release from project(VERSION) in CMakeLists.txt (its one source) and the
# `git describe` of the tree at build time, so a rebuild after a commit updates the provenance
# written by every tool.
set(TOMODEM_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(tomodem_version_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${TOMODEM_VERSION_CPP}
          -DSEMANTIC=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/WriteVersion.cmake
  BYPRODUCTS ${TOMODEM_VERSION_CPP}
  COMMENT "Stamping git describe into version.cpp")

# tomodem_module(<name> SOURCES <files...> [DEPS <targets...>])
# A static library tomodem_<name>; headers are included as "<name>/<header>.hpp" from lib/.
function(tomodem_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(tomodem_${name} STATIC ${M_SOURCES})
  add_library(tomodem::${name} ALIAS tomodem_${name})
  target_include_directories(tomodem_${name} PUBLIC ${CMAKE_SOURCE_DIR}/lib)
  target_compile_options(tomodem_${name} PRIVATE ${TOMODEM_WARNINGS})
  target_link_libraries(tomodem_${name} PUBLIC ${M_DEPS})
endfunction()

# tomodem_executable(<name> <output-dir> SOURCES <files...> DEPS <targets...>)
# The shape shared by tools, tests and benchmarks: an executable in <output-dir> with the
# warnings on.
function(tomodem_executable name output_dir)
  cmake_parse_arguments(E "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${E_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${output_dir})
  target_compile_options(${name} PRIVATE ${TOMODEM_WARNINGS})
  target_link_libraries(${name} PRIVATE ${E_DEPS})
endfunction()

# tomodem_tool(<executable-name> SOURCES <files...> DEPS <targets...>)
# Installed into bin/, with a man page made from its --help (cmake/TomodemInstall.cmake).
function(tomodem_tool name)
  tomodem_executable(${name} ${CMAKE_BINARY_DIR}/bin ${ARGN})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set_property(GLOBAL APPEND PROPERTY TOMODEM_TOOLS ${name})
endfunction()

# tomodem_test(<name> SOURCES <files...> DEPS <targets...> [LABELS <labels...>])
# A GoogleTest executable whose cases ctest discovers one by one.
function(tomodem_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  tomodem_executable(${name} ${CMAKE_BINARY_DIR}/tests SOURCES ${T_SOURCES} DEPS ${T_DEPS})
  target_link_libraries(${name} PRIVATE tomodem_test_support GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests
    PROPERTIES LABELS "${T_LABELS}")
endfunction()

# tomodem_bench(<name> SOURCES <files...> DEPS <targets...>)
# A benchmark executable in bench/; run by `make bench`, never by ctest.
function(tomodem_bench name)
  tomodem_executable(${name} ${CMAKE_BINARY_DIR}/bench ${ARGN})
endfunction()
