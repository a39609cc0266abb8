tomodem_module(provenance SOURCES provenance.cpp DEPS tomodem::core nlohmann_json::nlohmann_json OpenSSL::Crypto)
