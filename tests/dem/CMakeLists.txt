# SPDX-License-Identifier: GPL-3.0-or-later
# Packings and materials the tests build for themselves (also used by bench/dem).
add_library(tomodem_dem_test_packings STATIC support/test_packings.cpp support/test_materials.cpp)
target_include_directories(tomodem_dem_test_packings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(tomodem_dem_test_packings PUBLIC tomodem::packing tomodem::dem
  PRIVATE tomodem::mesh tomodem::packer)

tomodem_test(test_dem_laws SOURCES test_laws.cpp DEPS tomodem::dem LABELS dem)
tomodem_test(test_dem_model SOURCES test_model.cpp DEPS tomodem::dem tomodem_dem_test_packings
  LABELS dem)
tomodem_test(test_dem_loading SOURCES test_loading.cpp DEPS tomodem::dem tomodem_dem_test_packings
  LABELS dem)
tomodem_test(test_dem_limit_state_stop SOURCES test_limit_state_stop.cpp DEPS tomodem::dem
  tomodem_dem_test_packings LABELS dem)
tomodem_test(test_dem_extreme SOURCES test_extreme.cpp DEPS tomodem::dem tomodem_dem_test_packings
  LABELS dem)
tomodem_test(test_dem_sheared_links SOURCES test_sheared_links.cpp DEPS tomodem::dem
  tomodem_dem_test_packings LABELS dem)
tomodem_test(test_dem_scene_file SOURCES test_scene_file.cpp DEPS tomodem::dem LABELS dem)
tomodem_test(test_dem_linear_network SOURCES test_linear_network.cpp
  DEPS tomodem::dem tomodem_dem_test_packings LABELS dem)
tomodem_test(test_dem_confinement SOURCES test_confinement.cpp
  DEPS tomodem::dem tomodem_dem_test_packings LABELS dem)
tomodem_test(test_dem_loading_paths SOURCES test_loading_paths.cpp
  DEPS tomodem::dem tomodem_dem_test_packings LABELS dem)
tomodem_test(test_dem_snapshots SOURCES test_snapshots.cpp
  DEPS tomodem::dem tomodem_dem_test_packings LABELS dem)
tomodem_test(test_dem_leave_outs SOURCES test_leave_outs.cpp
  DEPS tomodem::dem tomodem_dem_test_packings LABELS dem)
tomodem_test(test_dem_density_scaling SOURCES test_density_scaling.cpp
  DEPS tomodem::calibrate tomodem_dem_test_packings LABELS dem)
# XDMF descriptions checked against the HDF5 they name (also by dem-run's tests).
add_library(tomodem_dem_test_xdmf STATIC support/test_xdmf.cpp)
target_include_directories(tomodem_dem_test_xdmf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(tomodem_dem_test_xdmf PUBLIC tomodem_test_support
  PRIVATE tomodem::h5 nlohmann_json::nlohmann_json fmt::fmt)
tomodem_test(test_dem_result_xdmf SOURCES test_result_xdmf.cpp
  DEPS tomodem::dem tomodem_dem_test_xdmf nlohmann_json::nlohmann_json LABELS dem)
