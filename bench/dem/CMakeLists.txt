tomodem_bench(bench_dem_speed SOURCES bench_dem_speed.cpp DEPS tomodem::dem tomodem_dem_test_packings)
tomodem_bench(bench_dem_accuracy SOURCES bench_dem_accuracy.cpp DEPS tomodem::dem tomodem_dem_test_packings)
tomodem_bench(bench_gauges SOURCES bench_gauges.cpp DEPS tomodem::calibrate tomodem_dem_test_packings)
