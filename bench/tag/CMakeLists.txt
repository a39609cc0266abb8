# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_bench(bench_tag SOURCES bench_tag.cpp
  DEPS tomodem::tag tomodem::packer tomodem::mesh tomodem::phantom fmt::fmt)
