# SPDX-License-Identifier: GPL-3.0-or-later
# What `cmake --install build [--prefix P]` (and `make install PREFIX=P`) puts where:
#   bin/                          the tools (tomodem_tool() installs each)
#   share/tomodem/pipelines/      the Make pipelines; installed, they take their tools from
#                                 ../../bin (common.mk)
#   share/tomodem/sample_data/    the bundled phantom scan the demo runs on
#   share/tomodem/examples/       example dem-run scenes
#   share/doc/tomodem/            README, LICENSE, CITATION.cff and docs/
#   share/man/man1/               one page per tool, made by help2man from its --help
set(TOMODEM_DATADIR ${CMAKE_INSTALL_DATADIR}/tomodem)
install(DIRECTORY pipelines/ DESTINATION ${TOMODEM_DATADIR}/pipelines USE_SOURCE_PERMISSIONS)
install(DIRECTORY sample_data/ DESTINATION ${TOMODEM_DATADIR}/sample_data)
install(DIRECTORY examples/ DESTINATION ${TOMODEM_DATADIR}/examples)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})

option(TOMODEM_MAN_PAGES "Make a man page per tool from its --help (needs help2man)" ON)
if(TOMODEM_MAN_PAGES)
  find_program(TOMODEM_HELP2MAN help2man)
  if(NOT TOMODEM_HELP2MAN)
    message(WARNING "tomodem: help2man not found: no man pages (apt-get install help2man, or "
                    "-DTOMODEM_MAN_PAGES=OFF)")
  else()
    get_property(tools GLOBAL PROPERTY TOMODEM_TOOLS)
    set(pages "")
    foreach(tool ${tools})
      set(page ${CMAKE_BINARY_DIR}/man/${tool}.1)
      add_custom_command(OUTPUT ${page}
        COMMAND ${CMAKE_COMMAND} -DHELP2MAN=${TOMODEM_HELP2MAN} -DTOOL=$<TARGET_FILE:${tool}>
                -DOUTPUT=${page} -DSEE_ALSO=${CMAKE_SOURCE_DIR}/cmake/man-see-also.h2m
                -P ${CMAKE_SOURCE_DIR}/cmake/ManPage.cmake
        DEPENDS ${tool} ${CMAKE_SOURCE_DIR}/cmake/ManPage.cmake
                ${CMAKE_SOURCE_DIR}/cmake/man-see-also.h2m
        COMMENT "Man page of ${tool}")
      list(APPEND pages ${page})
    endforeach()
    add_custom_target(man_pages ALL DEPENDS ${pages})
    install(FILES ${pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  endif()
endif()
