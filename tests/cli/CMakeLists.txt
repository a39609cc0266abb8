# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_cli SOURCES test_atomic_output.cpp test_option_checks.cpp test_progress.cpp test_tool_log.cpp DEPS tomodem::cli LABELS cli)
