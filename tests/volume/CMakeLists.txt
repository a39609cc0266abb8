# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_volume SOURCES test_nrrd.cpp test_roi.cpp test_scan_io.cpp test_vdb_io.cpp
  DEPS tomodem::volume ${OpenCV_LIBS} TIFF::TIFF ZLIB::ZLIB LABELS volume)
