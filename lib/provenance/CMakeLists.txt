# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_module(provenance SOURCES provenance.cpp DEPS tomodem::core nlohmann_json::nlohmann_json OpenSSL::Crypto)
