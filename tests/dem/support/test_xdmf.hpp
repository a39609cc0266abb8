// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Checks an XDMF file against the HDF5 files it names, as ParaView would need them: parsed by
// Python's XML parser (an independent reader), each HDF5 DataItem's dataset present with the
// declared dimensions and number type, each hyperslab inside its dataset, each attribute as
// long as its grid.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace tomodem::test {

struct XdmfGrid {
    std::string name;
    std::size_t points = 0;
    bool has_time = false;
    double time = 0; // <Time Value>, read back exactly
    std::vector<std::string> attributes;
};

struct XdmfCheck {
    std::vector<std::string> problems; // one line each; empty when the file is sound
    std::vector<XdmfGrid> grids;       // uniform grids, in order (those of a collection too)
    std::map<std::string, std::vector<std::string>> collections; // name: its grids' names
    std::string provenance_json; // the provenance comment's text, JSON
};

XdmfCheck check_xdmf(const std::filesystem::path& xmf);

} // namespace tomodem::test
