# SPDX-License-Identifier: GPL-3.0-or-later
# Numeric options of every tool: NaN, infinities, negatives and zero counts are refused.
tomodem_test(test_tool_options SOURCES test_numeric_options.cpp LABELS tools)
add_dependencies(test_tool_options calibrate convert-scan dem-run extract-curves import-packing
  make-phantom mesh-cube pack-spheres score-segmentation segment-aggregates segment-pores
  tag-phases)
