tomodem_module(cli SOURCES tool.cpp atomic_output.cpp progress.cpp DEPS tomodem::provenance tomodem_cli11 fmt::fmt)
