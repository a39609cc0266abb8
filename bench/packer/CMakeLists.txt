# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_bench(bench_packer SOURCES bench_packer.cpp
  DEPS tomodem::packer tomodem::mesh nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX fmt::fmt)
target_compile_definitions(bench_packer PRIVATE TOMODEM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(bench_packer pack-spheres)
