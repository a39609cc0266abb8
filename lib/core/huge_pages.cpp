// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/huge_pages.hpp"

#include <cstdint>
#include <cstdlib>
#include <new>
#include <sys/mman.h>

namespace tomodem {

void advise_huge_pages(void* data, std::size_t bytes) {
    constexpr std::uintptr_t huge_page = std::uintptr_t{1} << 21;
    if (bytes < 2 * huge_page)
        return;
    const auto begin = reinterpret_cast<std::uintptr_t>(data);
    const std::uintptr_t first = (begin + huge_page - 1) & ~(huge_page - 1);
    const std::uintptr_t last = (begin + bytes) & ~(huge_page - 1);
    // A refusal (no THP in this kernel) leaves ordinary pages: nothing to report.
    if (last > first)
        madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

} // namespace tomodem

// The replaceable allocation functions ([new.delete.single]): malloc and free as libstdc++'s
// own, with the advice in between. The array and nothrow forms call these.
void* operator new(std::size_t bytes) {
    for (;;) {
        if (void* p = std::malloc(bytes == 0 ? 1 : bytes)) {
            tomodem::advise_huge_pages(p, bytes);
            return p;
        }
        const std::new_handler handler = std::get_new_handler();
        if (!handler)
            throw std::bad_alloc();
        handler();
    }
}

void operator delete(void* p) noexcept {
    std::free(p);
}

void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}
