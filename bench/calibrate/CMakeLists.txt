# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_bench(bench_calibrate SOURCES bench_calibrate.cpp
  DEPS tomodem::calibrate tomodem_dem_test_packings)
