# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_bench(bench_local_std SOURCES bench_local_std.cpp DEPS tomodem::segment OpenMP::OpenMP_CXX)

# The tools' speed and memory: a script in bench/ beside the executables, run by `make bench`.
set(TOMODEM_BIN_DIR ${CMAKE_BINARY_DIR}/bin)
set(TOMODEM_BENCH_DIR ${CMAKE_BINARY_DIR}/bench)
configure_file(bench_segment_tools.sh.in ${CMAKE_BINARY_DIR}/bench/bench_segment_tools @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ
  WORLD_EXECUTE)
configure_file(scipy_paper_method.py ${CMAKE_BINARY_DIR}/bench/scipy_paper_method.py COPYONLY)
