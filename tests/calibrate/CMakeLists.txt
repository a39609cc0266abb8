# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_calibrate SOURCES test_hentz.cpp test_elastic.cpp test_strength.cpp test_compaction.cpp test_friction.cpp test_interface.cpp test_targets_file.cpp test_search.cpp test_measure.cpp
  DEPS tomodem::calibrate tomodem_dem_test_packings tomodem_test_support LABELS calibrate dem)
