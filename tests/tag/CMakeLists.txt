# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_tag SOURCES test_laguerre.cpp test_overlay.cpp
  DEPS tomodem::tag tomodem::packing LABELS tag)
