# docs/formats.md against the files the tools really write.
tomodem_test(test_formats_doc SOURCES test_formats_doc.cpp
  DEPS tomodem::volume tomodem::h5 nlohmann_json::nlohmann_json LABELS docs)
add_dependencies(test_formats_doc make-phantom import-packing segment-pores segment-aggregates)
