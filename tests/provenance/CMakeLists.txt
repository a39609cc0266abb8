tomodem_test(test_provenance SOURCES test_provenance.cpp DEPS tomodem::provenance LABELS provenance)
