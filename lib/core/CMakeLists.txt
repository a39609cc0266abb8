# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_module(core SOURCES text.cpp bounds.cpp output_file.cpp huge_pages.cpp ${TOMODEM_VERSION_CPP} DEPS fmt::fmt)
add_dependencies(tomodem_core tomodem_version_stamp)
set_source_files_properties(${TOMODEM_VERSION_CPP} PROPERTIES GENERATED TRUE)
