tomodem_bench(bench_local_std SOURCES bench_local_std.cpp DEPS tomodem::segment OpenMP::OpenMP_CXX)
