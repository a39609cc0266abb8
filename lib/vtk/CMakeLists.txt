tomodem_module(vtk SOURCES vtk_xml.cpp)
