# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_core SOURCES test_text.cpp test_huge_pages.cpp DEPS tomodem::core LABELS core)
