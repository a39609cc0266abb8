# SPDX-License-Identifier: GPL-3.0-or-later
# OpenVDB, libtiff, OpenCV and zlib stay inside the .cpp files; users of volume/ only see dense volumes.
tomodem_module(volume SOURCES nrrd.cpp raw_volume.cpp roi.cpp scan_io.cpp vdb_io.cpp
  DEPS tomodem::core nlohmann_json::nlohmann_json fmt::fmt)
target_link_libraries(tomodem_volume PRIVATE ${OpenCV_LIBS} OpenVDB::openvdb TIFF::TIFF ZLIB::ZLIB)
