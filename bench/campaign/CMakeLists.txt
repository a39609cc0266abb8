# SPDX-License-Identifier: GPL-3.0-or-later
# The campaign's time to solution against a slower reference run (issue 11): a script beside the
# other benchmarks, run by hand (it takes the campaign's time twice, the reference's longer).
set(TOMODEM_BIN_DIR ${CMAKE_BINARY_DIR}/bin)
set(TOMODEM_SOURCE_DIR ${CMAKE_SOURCE_DIR})
set(TOMODEM_BENCH_DIR ${CMAKE_BINARY_DIR}/bench)
configure_file(bench_campaign.sh.in ${CMAKE_BINARY_DIR}/bench/bench_campaign @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ
  WORLD_EXECUTE)
configure_file(compare_campaigns.sh ${CMAKE_BINARY_DIR}/bench/compare_campaigns COPYONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ
  WORLD_EXECUTE)
