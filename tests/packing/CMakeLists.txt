# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_packing SOURCES test_packing_file.cpp test_text_packing.cpp
  DEPS tomodem::packing LABELS packing)
