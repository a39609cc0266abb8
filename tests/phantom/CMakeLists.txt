# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_phantom SOURCES test_phantom.cpp DEPS tomodem::phantom LABELS phantom)
