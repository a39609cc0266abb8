# SPDX-License-Identifier: GPL-3.0-or-later
# The discrete model (paper §3): laws/ (pure laws), model/ (parameters, links, the concrete
# interaction model), engine/ (arrays, neighbour search, integrator, time step), loading/ (walls,
# servo, scenes, the limit-state stop rule, which analyses a stage as curves/ analyses a result), io/ (scene file, result file, ParaView snapshots).
tomodem_module(dem SOURCES
  model/parameters.cpp model/cohesive_links.cpp model/concrete_model.cpp model/linear_network.cpp model/specimen.cpp
  engine/neighbour_grid.cpp engine/strain_fit.cpp engine/engine.cpp engine/state_io.cpp loading/cell.cpp loading/protocol.cpp loading/limit_state_watch.cpp simulation.cpp
  io/toml_text.cpp io/scene_keys.cpp io/scene_file.cpp io/material_file.cpp io/result_file.cpp io/snapshots.cpp io/checkpoint.cpp
  DEPS tomodem::core tomodem::curves tomodem::packing tomodem::h5 tomodem::vtk tomodem_toml Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt)
if(TOMODEM_NATIVE)
  target_compile_options(tomodem_dem PRIVATE -march=native)
endif()
# Square roots as instructions, also in vector loops (the shear kinematics, pair_kinematics.hpp):
# no code of the module reads errno.
target_compile_options(tomodem_dem PRIVATE -fno-math-errno)
# GCC 12 warns of an uninitialised variable inside its own AVX-512 intrinsics when Eigen's sparse
# solver is built for the native CPU (a false positive in a system header).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(model/linear_network.cpp PROPERTIES COMPILE_OPTIONS
    -Wno-maybe-uninitialized)
endif()
