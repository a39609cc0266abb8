# SPDX-License-Identifier: GPL-3.0-or-later
# Writes version.cpp: the release (CMake's project VERSION, passed as SEMANTIC) and the source
# tree's `git describe`, touching the file only when they change. Run at every build, so a
# rebuild after a commit updates the provenance written by every tool.
execute_process(COMMAND git describe --long --always --dirty --tags
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE rc ERROR_QUIET)
if(NOT rc EQUAL 0 OR describe STREQUAL "")
  set(describe "unknown")
endif()
# A release commit's tag must name the version the build prints.
if(describe MATCHES "^(v[^-]*)-0-g" AND NOT CMAKE_MATCH_1 STREQUAL "v${SEMANTIC}")
  message(WARNING "tomodem: HEAD is tagged ${CMAKE_MATCH_1} but CMakeLists.txt says VERSION "
                  "${SEMANTIC}; fix one of them")
endif()
# The commit sits in a section of its own, at a fixed size: pipelines/tool-content-hash hashes a
# tool with that section zeroed, so a rebuild that changes only the commit changes no hash.
string(SUBSTRING "${describe}" 0 63 describe)
string(CONCAT content "namespace tomodem {\n"
  "const char* semantic_version() { return \"${SEMANTIC}\"; }\n"
  "[[gnu::section(\".tomodem_commit\"), gnu::used]] static const char commit[64] = \"${describe}\";\n"
  "const char* git_describe() { return commit; }\n"
  "} // namespace tomodem\n")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL content)
  file(WRITE ${OUTPUT} "${content}")
endif()
