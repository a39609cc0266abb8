# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_module(cli SOURCES tool.cpp atomic_output.cpp option_checks.cpp progress.cpp DEPS tomodem::provenance tomodem_cli11 fmt::fmt)
