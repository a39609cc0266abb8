# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_provenance SOURCES test_provenance.cpp DEPS tomodem::provenance LABELS provenance)
