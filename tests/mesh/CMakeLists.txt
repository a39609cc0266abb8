# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_mesh SOURCES test_tet_mesh.cpp test_mesh_file.cpp test_box_mesher.cpp
  DEPS tomodem::mesh tomodem::h5 LABELS mesh)
