// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Region of interest and binning of a dense volume, as small pure functions.
//   - A region of interest is a box of voxel indices, half-open on each axis: "x0:x1,y0:y1,z0:z1"
//     keeps x0 <= i < x1 and so on; a missing bound is the scan's edge (":" keeps the axis).
//   - Binning by b replaces each b x b x b block by its mean (rounded to the nearest value,
//     halves away from zero, for integer types), so the voxel size is multiplied by b. A box whose
//     extent is not a multiple of b on every axis is refused rather than cut: the last voxels would
//     silently vanish, or a partial block would average fewer voxels (another noise level) than its
//     neighbours.
// Every output keeps the convention of volume.hpp: its own voxel (0, 0, 0) has its corner at
// the origin of its frame; the box's corner in the source's frame is box_origin_m.
#include "volume/volume.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>

namespace tomodem::volume {

inline constexpr const char* roi_help =
    "Region of interest x0:x1,y0:y1,z0:z1 in voxel indices of the scan, from 0, x1 excluded; a "
    "missing bound is the scan's edge (:,:,100:300 keeps slices 100 to 299). Only its slices "
    "are read from a slice directory or multipage TIFF";
inline constexpr const char* roi_mm_help =
    "Region of interest x0:x1,y0:y1,z0:z1 in mm from the scan's corner (its voxel 0's corner), "
    "each bound rounded to the nearest voxel boundary; a missing bound is the scan's edge";
inline constexpr const char* bin_help =
    "Binning factor b: the mean of each b x b x b block of voxels (after --roi) becomes one "
    "voxel b times larger; the extent must be a multiple of b on every axis";

/// Voxel indices [begin, end) on x, y, z.
struct Box {
    std::array<std::int64_t, 3> begin{0, 0, 0}, end{0, 0, 0};
    Dims dims() const { return {end[0] - begin[0], end[1] - begin[1], end[2] - begin[2]}; }
    /// "x0:x1,y0:y1,z0:z1", the form parse_roi reads.
    std::string text() const;
};

inline Box whole(const Dims& d) {
    return {{0, 0, 0}, {d.nx, d.ny, d.nz}};
}

/// A box as given, before the scan's size is known: a missing end is the scan's edge.
struct RoiSpec {
    std::array<std::int64_t, 3> begin{0, 0, 0};
    std::array<std::optional<std::int64_t>, 3> end;
};

/// Reads "x0:x1,y0:y1,z0:z1" (non-negative integers, either bound of an axis may be left out);
/// throws InputError with a one-line message otherwise.
RoiSpec parse_roi(const std::string& text);
/// The same box given in mm from the scan's corner (its voxel (0, 0, 0)'s corner), each bound
/// rounded to the nearest voxel boundary.
RoiSpec parse_roi_mm(const std::string& text, const std::array<double, 3>& voxel_size_m);

/// [begin, end) of one axis (0 x, 1 y, 2 z) of a scan with n voxels on it; throws InputError if
/// it is empty or reaches past the scan.
std::array<std::int64_t, 2> resolve_axis(const RoiSpec& roi, int axis, std::int64_t n);
/// The box in a scan of these dimensions (resolve_axis on each axis).
Box resolve_roi(const RoiSpec& roi, const Dims& dims);

/// Corner of the box in the frame of the volume it was cut from, m.
std::array<double, 3> box_origin_m(const Box& box, const std::array<double, 3>& voxel_size_m);

/// The voxels of `box` (which must lie inside v) as a volume of their own, same voxel size.
template <class T> Volume<T> crop(const Volume<T>& v, const Box& box) {
    Volume<T> out(box.dims(), v.voxel_size_m);
    const auto& d = out.dims;
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y) {
            const T* row = &v(box.begin[0], box.begin[1] + y, box.begin[2] + z);
            std::copy(row, row + d.nx, &out(0, y, z));
        }
    return out;
}

/// Throws InputError unless b >= 1 and b divides each of the dimensions (see above).
void check_binning(const Dims& dims, std::int64_t b);

/// Mean over b x b x b blocks (check_binning first); voxel size times b.
template <class T> Volume<T> bin(const Volume<T>& v, std::int64_t b) {
    check_binning(v.dims, b);
    const auto bd = static_cast<double>(b);
    Volume<T> out({v.dims.nx / b, v.dims.ny / b, v.dims.nz / b},
                  {v.voxel_size_m[0] * bd, v.voxel_size_m[1] * bd, v.voxel_size_m[2] * bd});
    const double count = bd * bd * bd;
    const auto& d = out.dims;
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x) {
                double sum = 0; // exact for integer voxels: b^3 * 2^32 is far below 2^53
                for (std::int64_t k = z * b; k < (z + 1) * b; ++k)
                    for (std::int64_t j = y * b; j < (y + 1) * b; ++j)
                        for (std::int64_t i = x * b; i < (x + 1) * b; ++i)
                            sum += static_cast<double>(v(i, j, k));
                const double mean = sum / count;
                if constexpr (std::is_integral_v<T>)
                    out(x, y, z) = static_cast<T>(std::llround(mean));
                else
                    out(x, y, z) = static_cast<T>(mean);
            }
    return out;
}

} // namespace tomodem::volume
