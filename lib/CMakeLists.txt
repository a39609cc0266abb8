# SPDX-License-Identifier: GPL-3.0-or-later
# One static library per module (tomodem::<module>), each declared in lib/<module>/CMakeLists.txt.
# Modules are added in dependency order; a new module appends its name here.
set(TOMODEM_MODULES core provenance cli h5 vtk volume packing phantom)
file(GLOB extra_modules LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(m ${TOMODEM_MODULES})
  add_subdirectory(${m})
endforeach()
# Modules added after the foundation (segment, mesh, tag, dem, curves, ...) register themselves
# by existing: any lib/<dir>/CMakeLists.txt not listed above is added, in alphabetical order.
foreach(dir ${extra_modules})
  get_filename_component(name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT name IN_LIST TOMODEM_MODULES)
    add_subdirectory(${dir})
  endif()
endforeach()
