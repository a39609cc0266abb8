tomodem_test(test_phantom SOURCES test_phantom.cpp DEPS tomodem::phantom LABELS phantom)
