# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_module(phantom SOURCES phantom.cpp DEPS tomodem::volume Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt)
