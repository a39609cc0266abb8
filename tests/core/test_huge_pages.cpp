// SPDX-License-Identifier: GPL-3.0-or-later
// Large allocations are advised for transparent huge pages before they are first written: the
// mapping that holds a 16 MiB vector carries the kernel's `hg` flag (MADV_HUGEPAGE) in
// /proc/self/smaps, whatever the kernel then backs it with.
#include <cstdint>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <vector>

namespace {

/// The VmFlags of the mapping of this process that contains `address`, or "" if none does.
std::string mapping_flags(const void* address) {
    const auto a = reinterpret_cast<std::uintptr_t>(address);
    std::ifstream smaps("/proc/self/smaps");
    std::string line;
    bool inside = false;
    while (std::getline(smaps, line)) {
        std::uintptr_t begin = 0, end = 0;
        char dash = 0;
        std::istringstream range(line);
        if (range >> std::hex >> begin >> dash >> end && dash == '-') {
            inside = begin <= a && a < end;
            continue;
        }
        if (inside && line.rfind("VmFlags:", 0) == 0)
            return line.substr(8);
    }
    return "";
}

} // namespace

TEST(HugePages, ALargeVectorIsAdvisedBeforeItIsWritten) {
    std::ifstream policy("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string modes;
    std::getline(policy, modes);
    if (modes.empty() || modes.find("[never]") != std::string::npos)
        GTEST_SKIP() << "this kernel offers no transparent huge pages ('" << modes << "')";
    const std::vector<char> volume(std::size_t{16} << 20, 1);
    const std::string flags = mapping_flags(volume.data() + volume.size() / 2);
    ASSERT_FALSE(flags.empty()) << "no mapping holds the vector";
    EXPECT_NE((" " + flags + " ").find(" hg "), std::string::npos) << "VmFlags:" << flags;
}
