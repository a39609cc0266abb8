// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/bounds.hpp"

#include <fmt/format.h>

namespace tomodem {

std::string Bounds::text(double scale) const {
    std::string s;
    const double a = low / scale, b = high / scale;
    if (std::isinf(high))
        s = fmt::format("{} {:g}", low_open ? ">" : ">=", a);
    else if (std::isinf(low))
        s = fmt::format("{} {:g}", high_open ? "<" : "<=", b);
    else
        s = fmt::format("in {}{:g}, {:g}{}", low_open ? "(" : "[", a, b, high_open ? ")" : "]");
    return infinite_allowed ? s + ", or inf" : s;
}

} // namespace tomodem
