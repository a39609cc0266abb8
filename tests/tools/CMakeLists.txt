# SPDX-License-Identifier: GPL-3.0-or-later
# Command-line behaviour of each executable, one folder per tool (tests/tools/<tool>/).
file(GLOB tool_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${tool_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
