# SPDX-License-Identifier: GPL-3.0-or-later
# Tests mirror lib/ and tools/: one folder per module, tools/ for the executables' behaviour.
include(GoogleTest)

add_library(tomodem_test_support STATIC support/test_support.cpp)
target_include_directories(tomodem_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(tomodem_test_support PUBLIC
  TOMODEM_BIN_DIR="${CMAKE_BINARY_DIR}/bin" TOMODEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(tomodem_test_support PUBLIC GTest::gtest)

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
