# SPDX-License-Identifier: GPL-3.0-or-later
# One thin main per executable: parse arguments, call the library, report.
tomodem_tool(make-phantom SOURCES make_phantom.cpp DEPS tomodem::cli tomodem::phantom tomodem::segment)
tomodem_tool(import-packing SOURCES import_packing.cpp DEPS tomodem::cli tomodem::packing)
tomodem_tool(convert-scan SOURCES convert_scan.cpp DEPS tomodem::cli tomodem::volume tomodem::segment)
tomodem_tool(tomodem-info SOURCES tomodem_info.cpp DEPS tomodem::cli tomodem::volume tomodem::packing)
tomodem_tool(extract-curves SOURCES extract_curves.cpp DEPS tomodem::cli tomodem::curves)
tomodem_tool(mesh-cube SOURCES mesh_cube.cpp DEPS tomodem::cli tomodem::mesh tomodem::packer)
tomodem_tool(pack-spheres SOURCES pack_spheres.cpp DEPS tomodem::cli tomodem::mesh tomodem::packer)
tomodem_tool(tag-phases SOURCES tag_phases.cpp DEPS tomodem::cli tomodem::tag tomodem::segment
  tomodem::volume)
tomodem_tool(dem-run SOURCES dem_run.cpp DEPS tomodem::cli tomodem::dem)
tomodem_tool(segment-pores SOURCES segment_pores.cpp DEPS tomodem::cli tomodem::segment)
tomodem_tool(segment-aggregates SOURCES segment_aggregates.cpp DEPS tomodem::cli tomodem::segment)
tomodem_tool(score-segmentation SOURCES score_segmentation.cpp DEPS tomodem::cli tomodem::segment)
tomodem_tool(calibrate SOURCES calibrate.cpp DEPS tomodem::cli tomodem::calibrate)
