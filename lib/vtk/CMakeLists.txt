# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_module(vtk SOURCES vtk_xml.cpp DEPS tomodem::core)
