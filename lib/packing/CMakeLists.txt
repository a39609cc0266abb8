# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_module(packing SOURCES packing.cpp text_packing.cpp lammps_packing.cpp DEPS tomodem::h5 fmt::fmt)
