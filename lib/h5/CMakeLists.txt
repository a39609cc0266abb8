# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_module(h5 SOURCES file.cpp DEPS tomodem::core tomodem_hdf5)
