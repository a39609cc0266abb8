# SPDX-License-Identifier: GPL-3.0-or-later
# The CGAL Delaunay triangulation stays inside delaunay_cells.cpp.
tomodem_module(packer SOURCES sphere_geometry.cpp jerier_packer.cpp delaunay_cells.cpp packing_stats.cpp sizing.cpp
  DEPS tomodem::mesh tomodem::packing OpenMP::OpenMP_CXX fmt::fmt)
target_link_libraries(tomodem_packer PRIVATE CGAL::CGAL)
# GCC reports this middle-end warning inside inlined CGAL code, ignoring that it is a system header.
set_source_files_properties(delaunay_cells.cpp PROPERTIES
  COMPILE_OPTIONS "-Wno-null-dereference;-Wno-maybe-uninitialized")
