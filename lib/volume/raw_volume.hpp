// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Voxels as a file stores them, before they become gray levels, shared by the readers and
// writers of scan_io.cpp and nrrd.cpp (internal to volume/).
#include "volume/volume.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

namespace tomodem::volume {

enum class Element { u8, i8, u16, i16, u32, i32, f32 };

/// "uint8", "int16", ..., "float32".
const char* element_name(Element e);
std::size_t element_bytes(Element e);

/// Voxels as stored, native byte order, x fastest.
struct RawVolume {
    Element type = Element::u8;
    Dims dims;
    std::vector<unsigned char> bytes;
    unsigned char* slice(std::int64_t z) {
        return bytes.data() + static_cast<std::size_t>(z * dims.nx * dims.ny) * element_bytes(type);
    }
    /// From the other byte order (a big-endian file's voxels) to this machine's.
    void reverse_byte_order();
};

/// Calls `f` with a value of the C++ type of `e`.
template <class F> void with_element_type(Element e, F&& f) {
    switch (e) {
    case Element::u8:
        return f(std::uint8_t{});
    case Element::i8:
        return f(std::int8_t{});
    case Element::u16:
        return f(std::uint16_t{});
    case Element::i16:
        return f(std::int16_t{});
    case Element::u32:
        return f(std::uint32_t{});
    case Element::i32:
        return f(std::int32_t{});
    case Element::f32:
        return f(float{});
    }
}

/// Writes `v`'s values to `out` as `Stored` (this machine's byte order), converting them only
/// when the types differ.
template <class Stored, class T> void write_values_as(std::ostream& out, const Volume<T>& v) {
    if constexpr (std::is_same_v<Stored, T>) {
        out.write(reinterpret_cast<const char*>(v.values.data()),
                  static_cast<std::streamsize>(v.values.size() * sizeof(T)));
    } else {
        const std::vector<Stored> stored(v.values.begin(), v.values.end());
        out.write(reinterpret_cast<const char*>(stored.data()),
                  static_cast<std::streamsize>(stored.size() * sizeof(Stored)));
    }
}

/// The whitespace-separated numbers of a header's `key` (MetaImage, NRRD), exactly `expected`
/// of them; otherwise an InputError naming `header`.
std::vector<double> header_numbers(const std::string& header, const std::string& key,
                                   const std::string& value, std::size_t expected);

/// A length unit's size in metres ("mm", "um", "µm", "micron", "cm", "m", "nm", "inch"), any
/// case; nothing for a unit we do not know.
std::optional<double> length_unit_m(std::string unit);

/// Throws std::invalid_argument unless bit_depth is 8 or 16 and the gray levels fit in it.
void check_bit_depth(const Volume<std::uint16_t>& gray, int bit_depth);

/// 16 when every id fits in 16 bits (Fiji's native integer depth), else 32; a negative id is
/// refused (std::invalid_argument).
int id_bits(const Volume<std::int32_t>& ids);

} // namespace tomodem::volume
