# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_vtk SOURCES test_vtk_xml.cpp DEPS tomodem::vtk nlohmann_json::nlohmann_json LABELS vtk)
