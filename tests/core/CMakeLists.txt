tomodem_test(test_core SOURCES test_text.cpp DEPS tomodem::core LABELS core)
