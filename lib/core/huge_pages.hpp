// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Large allocations in memory the kernel may back with transparent huge pages. Where the
// kernel's policy is `madvise` (Debian's default), a volume of hundreds of MB is otherwise
// faulted in 4 KiB at a time on first touch; in a virtual machine those faults cost about as
// much as the segmentation's work on the volume (a quarter of segment-aggregates' time at 256^3).
// huge_pages.cpp therefore replaces the global operator new of every program linked with
// tomodem's core: an allocation of 4 MiB or more is advised before anyone writes to it, whatever
// container makes it (std::vector, Eigen, OpenVDB's trees).
#include <cstddef>

namespace tomodem {

/// Asks the kernel for huge pages over the whole 2 MiB pages inside [data, data + bytes);
/// does nothing for ranges under 4 MiB or where the kernel does not offer them.
void advise_huge_pages(void* data, std::size_t bytes);

} // namespace tomodem
