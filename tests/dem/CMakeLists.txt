tomodem_test(test_dem_laws SOURCES test_laws.cpp DEPS tomodem::dem LABELS dem)
