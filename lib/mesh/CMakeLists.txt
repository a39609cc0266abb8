# SPDX-License-Identifier: GPL-3.0-or-later
# CGAL Mesh_3 stays inside box_mesher.cpp (slow to compile); the rest is plain C++.
tomodem_module(mesh SOURCES tet_mesh.cpp mesh_file.cpp box_mesher.cpp
  DEPS tomodem::packing tomodem::h5 tomodem::vtk fmt::fmt)
target_link_libraries(tomodem_mesh PRIVATE CGAL::CGAL)
# GCC reports these two middle-end warnings inside inlined CGAL/Boost code, ignoring that the
# headers are system headers.
set_source_files_properties(box_mesher.cpp PROPERTIES
  COMPILE_OPTIONS "-Wno-null-dereference;-Wno-maybe-uninitialized")
