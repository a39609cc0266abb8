# SPDX-License-Identifier: GPL-3.0-or-later
# docs/formats.md against the files the tools really write.
tomodem_test(test_formats_doc SOURCES test_formats_doc.cpp
  DEPS tomodem::volume tomodem::h5 tomodem::core nlohmann_json::nlohmann_json LABELS docs)
add_dependencies(test_formats_doc make-phantom import-packing segment-pores segment-aggregates)

# docs/read_with_python.py (h5py), when python3-h5py is installed.
tomodem_test(test_python_example SOURCES test_python_example.cpp
  DEPS tomodem::packing tomodem::vtk tomodem::h5 tomodem_curves_test_support
  tomodem_dem_test_packings nlohmann_json::nlohmann_json LABELS docs)
add_dependencies(test_python_example dem-run)
