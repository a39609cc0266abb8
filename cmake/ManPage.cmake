# SPDX-License-Identifier: GPL-3.0-or-later
# Writes OUTPUT, the man page of TOOL, with help2man: NAME is the first sentence of the
# description the tool's --help opens with, the rest of the page its --help and --version.
execute_process(COMMAND ${TOOL} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${TOOL} --help failed")
endif()
string(FIND "${help}" "\nUsage:" usage)
string(SUBSTRING "${help}" 0 ${usage} description)
string(REPLACE "\n" " " description "${description}")
string(REGEX MATCH "^[^.:;]*" name "${description}")
string(STRIP "${name}" name)
get_filename_component(dir ${OUTPUT} DIRECTORY)
file(MAKE_DIRECTORY ${dir})
execute_process(COMMAND ${HELP2MAN} --no-info --section=1 --source=tomodem
                        --name=${name} --include=${SEE_ALSO} --output=${OUTPUT}.tmp ${TOOL}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man failed on ${TOOL}")
endif()
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
