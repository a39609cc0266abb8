# SPDX-License-Identifier: GPL-3.0-or-later
# A stand-in for dem-run's output, so the curve and figure stages run without it.
add_executable(synthetic-result synthetic_result_main.cpp)
set_target_properties(synthetic-result PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_compile_options(synthetic-result PRIVATE ${TOMODEM_WARNINGS})
target_link_libraries(synthetic-result PRIVATE tomodem_curves_test_support tomodem::cli)

tomodem_test(test_pipelines SOURCES test_pipelines.cpp DEPS tomodem::packing tomodem::volume nlohmann_json::nlohmann_json
  LABELS pipelines)
add_dependencies(test_pipelines synthetic-result make-phantom convert-scan segment-pores segment-aggregates mesh-cube
  pack-spheres import-packing tag-phases extract-curves)
target_compile_definitions(test_pipelines PRIVATE
  TOMODEM_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/tests" TOMODEM_BENCH_DIR="${CMAKE_BINARY_DIR}/bench")
