// SPDX-License-Identifier: GPL-3.0-or-later
#include "volume/raw_volume.hpp"

#include "core/error.hpp"
#include "core/text.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>

namespace tomodem::volume {

const char* element_name(Element e) {
    switch (e) {
    case Element::u8:
        return "uint8";
    case Element::i8:
        return "int8";
    case Element::u16:
        return "uint16";
    case Element::i16:
        return "int16";
    case Element::u32:
        return "uint32";
    case Element::i32:
        return "int32";
    case Element::f32:
        return "float32";
    }
    return "?";
}

std::size_t element_bytes(Element e) {
    switch (e) {
    case Element::u8:
    case Element::i8:
        return 1;
    case Element::u16:
    case Element::i16:
        return 2;
    default:
        return 4;
    }
}

void RawVolume::reverse_byte_order() {
    const std::size_t b = element_bytes(type);
    if (b == 1)
        return;
    for (std::size_t i = 0; i + b <= bytes.size(); i += b)
        std::reverse(bytes.begin() + static_cast<std::ptrdiff_t>(i),
                     bytes.begin() + static_cast<std::ptrdiff_t>(i + b));
}

std::vector<double> header_numbers(const std::string& header, const std::string& key,
                                   const std::string& value, std::size_t expected) {
    std::vector<double> out;
    for (auto field : split_fields(value, " \t")) {
        double v = 0;
        if (!parse_double(field, v))
            throw InputError("'" + header + "': " + key + " is not numeric: " + value);
        out.push_back(v);
    }
    if (out.size() != expected)
        throw InputError(
            fmt::format("'{}': {} needs {} values, found {}", header, key, expected, out.size()));
    return out;
}

std::optional<double> length_unit_m(std::string unit) {
    unit = to_lower(unit);
    if (unit == "m" || unit == "meter" || unit == "metre")
        return 1.0;
    if (unit == "cm")
        return 1e-2;
    if (unit == "mm")
        return 1e-3;
    if (unit == "micron" || unit == "microns" || unit == "um" || unit == "\xc2\xb5m" ||
        unit == "\xb5m" || unit == "\\u00b5m")
        return 1e-6;
    if (unit == "nm")
        return 1e-9;
    if (unit == "inch" || unit == "in")
        return 0.0254;
    return std::nullopt;
}

void check_bit_depth(const Volume<std::uint16_t>& gray, int bit_depth) {
    if (bit_depth != 8 && bit_depth != 16)
        throw std::invalid_argument("bit depth must be 8 or 16");
    if (bit_depth == 8 && std::any_of(gray.values.begin(), gray.values.end(),
                                      [](std::uint16_t v) { return v > 255; }))
        throw std::invalid_argument("8-bit output needs gray levels <= 255");
}

int id_bits(const Volume<std::int32_t>& ids) {
    const auto [lo, hi] = std::minmax_element(ids.values.begin(), ids.values.end());
    if (lo != ids.values.end() && *lo < 0)
        throw std::invalid_argument("ids must not be negative");
    return hi == ids.values.end() || *hi <= 65535 ? 16 : 32;
}

} // namespace tomodem::volume
