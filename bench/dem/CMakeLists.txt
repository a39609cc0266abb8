# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_bench(bench_dem_speed SOURCES bench_dem_speed.cpp DEPS tomodem::dem tomodem_dem_test_packings)
# The peer run: YADE's CPM, when yade is on PATH (bench_dem_speed runs it in the same process).
target_compile_definitions(bench_dem_speed
  PRIVATE TOMODEM_YADE_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/yade_cpm_speed.py")
tomodem_bench(bench_dem_accuracy SOURCES bench_dem_accuracy.cpp DEPS tomodem::dem tomodem_dem_test_packings)
tomodem_bench(bench_gauges SOURCES bench_gauges.cpp DEPS tomodem::calibrate tomodem_dem_test_packings)
