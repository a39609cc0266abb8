# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_h5 SOURCES test_h5_file.cpp DEPS tomodem::h5 LABELS h5)
