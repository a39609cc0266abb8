tomodem_test(test_vtk SOURCES test_vtk_xml.cpp DEPS tomodem::vtk LABELS vtk)
