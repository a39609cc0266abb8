# SPDX-License-Identifier: GPL-3.0-or-later
# The package as users and packagers get it: --version, provenance, CITATION.cff, an install
# into a scratch prefix, a build without tests, and the SPDX licence lines.
get_property(tools GLOBAL PROPERTY TOMODEM_TOOLS)
set(man_pages OFF)
if(TARGET man_pages)
  set(man_pages ON)
endif()
tomodem_test(test_packaging SOURCES test_packaging.cpp DEPS nlohmann_json::nlohmann_json
  LABELS packaging)
string(REPLACE ";" "," tool_list "${tools}")
target_compile_definitions(test_packaging PRIVATE
  TOMODEM_PROJECT_VERSION="${PROJECT_VERSION}" TOMODEM_TOOLS="${tool_list}"
  TOMODEM_BUILD_DIR="${CMAKE_BINARY_DIR}" TOMODEM_CMAKE="${CMAKE_COMMAND}"
  TOMODEM_MAN_PAGES=$<BOOL:${man_pages}>)
add_dependencies(test_packaging ${tools})
if(man_pages)
  add_dependencies(test_packaging man_pages)
endif()

# The tree's own check runs once its files carry the line (scripts/spdx-headers --add, which
# also gives CMakeLists.txt its line); before that it could only list every file.
file(STRINGS ${CMAKE_SOURCE_DIR}/CMakeLists.txt spdx REGEX "SPDX-License-Identifier")
if(spdx)
  add_test(NAME spdx_headers COMMAND ${CMAKE_SOURCE_DIR}/scripts/spdx-headers --check
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(spdx_headers PROPERTIES LABELS packaging)
endif()
