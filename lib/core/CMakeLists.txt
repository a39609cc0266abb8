tomodem_module(core SOURCES text.cpp ${TOMODEM_VERSION_CPP})
add_dependencies(tomodem_core tomodem_version_stamp)
set_source_files_properties(${TOMODEM_VERSION_CPP} PROPERTIES GENERATED TRUE)
