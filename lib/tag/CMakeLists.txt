# SPDX-License-Identifier: GPL-3.0-or-later
# CGAL's regular triangulation stays inside laguerre.cpp.
tomodem_module(tag SOURCES overlay.cpp laguerre.cpp
  DEPS tomodem::mesh tomodem::packing tomodem::volume tomodem::vtk OpenMP::OpenMP_CXX fmt::fmt)
target_link_libraries(tomodem_tag PRIVATE CGAL::CGAL)
# GCC reports these middle-end warnings inside inlined CGAL code, ignoring that it is a system header.
set_source_files_properties(laguerre.cpp PROPERTIES
  COMPILE_OPTIONS "-Wno-null-dereference;-Wno-maybe-uninitialized")
