// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Phase codes shared by label volumes, packings and the discrete model (the paper's Figure 3b):
// a voxel or sphere is background (untagged spheres count as mortar), mortar, aggregate or pore.
#include <cstdint>

namespace tomodem {

// Unscoped, so codes compare with the uint8_t values of files, but in their own namespace, so
// the names are always written Phase::mortar and do not leak into tomodem.
namespace phase_codes {
enum Phase : std::uint8_t { background = 0, mortar = 1, aggregate = 2, pore = 3 };
}
using phase_codes::Phase;
inline constexpr int phase_count = Phase::pore + 1; // codes 0 .. phase_count - 1

inline const char* phase_name(int phase) {
    switch (phase) {
    case Phase::background:
        return "background";
    case Phase::mortar:
        return "mortar";
    case Phase::aggregate:
        return "aggregate";
    case Phase::pore:
        return "pore";
    default:
        return "unknown";
    }
}

} // namespace tomodem
