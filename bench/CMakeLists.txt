# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmarks print figures (Google Benchmark or plain tables); `make bench` runs them, ctest never
# does. Each stage declares its benchmarks in bench/<stage>/CMakeLists.txt.
file(GLOB bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${bench_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
