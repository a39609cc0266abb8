#include "segment/local_std.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <stdexcept>
#include <vector>

namespace tomodem::segment {

namespace {

using Gray = volume::Volume<std::uint16_t>;
using Mask = volume::Volume<std::uint8_t>;
__extension__ typedef __int128 int128;

// n*S2 - S1^2 <= n^2 * 65535^2 stays below 2^63 while the window holds fewer voxels than this;
// larger windows compute that numerator in 128 bits.
constexpr std::int64_t max_voxels_for_int64 = 46340;

/// Voxels of a window of half-width r centred on i in [0, n), clipped at both ends.
inline std::int64_t clipped_count(std::int64_t i, std::int64_t r, std::int64_t n) {
    return std::min(i + r, n - 1) - std::max<std::int64_t>(i - r, 0) + 1;
}

/// The 2-D box sums of one slice (of I, I^2 and, with a support mask, the voxel count), produced
/// row by row in increasing y. Each row's x-box sums come from a prefix sum along x; the rows
/// are summed along y by a running sum over a small ring of x-summed rows.
template <bool Masked> class SliceBoxSums {
public:
    SliceBoxSums(std::int64_t nx, std::int64_t ny, int rx, int ry)
        : nx_(nx), ny_(ny), rx_(rx), ry_(ry),
          ring_rows_(std::min<std::int64_t>(2 * std::int64_t{ry} + 2, ny)),
          ring1_(static_cast<std::size_t>(ring_rows_ * nx)),
          ring2_(static_cast<std::size_t>(ring_rows_ * nx)),
          ringn_(Masked ? static_cast<std::size_t>(ring_rows_ * nx) : 0),
          pre1_(static_cast<std::size_t>(nx + 1)), pre2_(static_cast<std::size_t>(nx + 1)),
          pren_(Masked ? static_cast<std::size_t>(nx + 1) : 0), sum1_(static_cast<std::size_t>(nx)),
          sum2_(static_cast<std::size_t>(nx)), sumn_(Masked ? static_cast<std::size_t>(nx) : 0) {}

    /// Starts a new slice; the pointers must stay valid until its last row.
    void start(const std::uint16_t* slice, const std::uint8_t* support_slice) {
        slice_ = slice;
        support_ = support_slice;
        y_ = -1;
    }

    /// Advances to the next row (the first call gives row 0).
    void next_row() {
        ++y_;
        if (y_ == 0) {
            std::fill(sum1_.begin(), sum1_.end(), 0);
            std::fill(sum2_.begin(), sum2_.end(), 0);
            std::fill(sumn_.begin(), sumn_.end(), 0);
            for (std::int64_t y = 0; y <= std::min<std::int64_t>(ry_, ny_ - 1); ++y)
                add_row(x_box_row(y), +1);
            return;
        }
        if (y_ + ry_ < ny_)
            add_row(x_box_row(y_ + ry_), +1);
        if (y_ - ry_ - 1 >= 0)
            add_row(ring_slot(y_ - ry_ - 1), -1);
    }

    const std::int64_t* s1() const { return sum1_.data(); }
    const std::int64_t* s2() const { return sum2_.data(); }
    const std::int64_t* n() const { return sumn_.data(); }

private:
    std::size_t ring_slot(std::int64_t y) const {
        return static_cast<std::size_t>((y % ring_rows_) * nx_);
    }

    /// Computes the x-box sums of row y into its ring slot and returns the slot.
    std::size_t x_box_row(std::int64_t y) {
        const std::uint16_t* g = slice_ + y * nx_;
        pre1_[0] = pre2_[0] = 0;
        if constexpr (Masked) {
            const std::uint8_t* m = support_ + y * nx_;
            pren_[0] = 0;
            for (std::int64_t x = 0; x < nx_; ++x) {
                const std::int64_t in = m[x] != 0;
                const std::int64_t v = in * g[x];
                pre1_[x + 1] = pre1_[x] + v;
                pre2_[x + 1] = pre2_[x] + v * v;
                pren_[x + 1] = pren_[x] + in;
            }
        } else {
            for (std::int64_t x = 0; x < nx_; ++x) {
                const std::int64_t v = g[x];
                pre1_[x + 1] = pre1_[x] + v;
                pre2_[x + 1] = pre2_[x] + v * v;
            }
        }
        const std::size_t slot = ring_slot(y);
        std::int64_t* b1 = ring1_.data() + slot;
        std::int64_t* b2 = ring2_.data() + slot;
        std::int64_t* bn = Masked ? ringn_.data() + slot : nullptr;
        for (std::int64_t x = 0; x < nx_; ++x) {
            const auto hi = static_cast<std::size_t>(std::min(x + rx_ + 1, nx_));
            const auto lo = static_cast<std::size_t>(std::max<std::int64_t>(x - rx_, 0));
            b1[x] = pre1_[hi] - pre1_[lo];
            b2[x] = pre2_[hi] - pre2_[lo];
            if constexpr (Masked)
                bn[x] = pren_[hi] - pren_[lo];
        }
        return slot;
    }

    void add_row(std::size_t slot, std::int64_t sign) {
        const std::int64_t* b1 = ring1_.data() + slot;
        const std::int64_t* b2 = ring2_.data() + slot;
        for (std::int64_t x = 0; x < nx_; ++x) {
            sum1_[static_cast<std::size_t>(x)] += sign * b1[x];
            sum2_[static_cast<std::size_t>(x)] += sign * b2[x];
        }
        if constexpr (Masked) {
            const std::int64_t* bn = ringn_.data() + slot;
            for (std::int64_t x = 0; x < nx_; ++x)
                sumn_[static_cast<std::size_t>(x)] += sign * bn[x];
        }
    }

    std::int64_t nx_, ny_, rx_, ry_, ring_rows_;
    std::vector<std::int64_t> ring1_, ring2_, ringn_;
    std::vector<std::int64_t> pre1_, pre2_, pren_;
    std::vector<std::int64_t> sum1_, sum2_, sumn_;
    const std::uint16_t* slice_ = nullptr;
    const std::uint8_t* support_ = nullptr;
    std::int64_t y_ = -1;
};

/// sqrt(n*S2 - S1^2) / n, the population standard deviation of n values with sums S1 and S2.
template <bool Wide> inline float std_from_sums(std::int64_t n, std::int64_t s1, std::int64_t s2) {
    if (n <= 0)
        return 0.0f;
    double numerator;
    if constexpr (Wide)
        numerator = static_cast<double>(int128{n} * s2 - int128{s1} * s1);
    else
        numerator = static_cast<double>(n * s2 - s1 * s1);
    return static_cast<float>(std::sqrt(numerator) / static_cast<double>(n));
}

/// Filters output slices [z0, z1): the window sums along z are running sums, updated per slice
/// with the 2-D sums of the slice entering and of the slice leaving the window.
template <bool Masked, bool Wide>
void filter_slab(const Gray& gray, const Mask* support, const BoxWindow& w, std::int64_t z0,
                 std::int64_t z1, volume::Volume<float>& out) {
    const auto& d = gray.dims;
    const std::int64_t nx = d.nx, ny = d.ny, nz = d.nz;
    const auto plane = static_cast<std::size_t>(nx * ny);
    const std::uint8_t* mask = Masked ? support->values.data() : nullptr;
    auto slice_of = [&](std::int64_t z) { return gray.values.data() + z * nx * ny; };
    auto mask_of = [&](std::int64_t z) { return Masked ? mask + z * nx * ny : nullptr; };

    SliceBoxSums<Masked> entering(nx, ny, w.rx, w.ry), leaving(nx, ny, w.rx, w.ry);
    std::vector<std::int64_t> z1s(plane, 0), z2s(plane, 0), zns(Masked ? plane : 0, 0);
    std::vector<std::int64_t> count_x(static_cast<std::size_t>(nx));
    for (std::int64_t x = 0; x < nx; ++x)
        count_x[static_cast<std::size_t>(x)] = clipped_count(x, w.rx, nx);

    auto accumulate = [&](const SliceBoxSums<Masked>& s, std::size_t row, std::int64_t sign) {
        const std::int64_t *a1 = s.s1(), *a2 = s.s2(), *an = s.n();
        std::int64_t *t1 = z1s.data() + row, *t2 = z2s.data() + row;
        for (std::int64_t x = 0; x < nx; ++x) {
            t1[x] += sign * a1[x];
            t2[x] += sign * a2[x];
        }
        if constexpr (Masked) {
            std::int64_t* tn = zns.data() + row;
            for (std::int64_t x = 0; x < nx; ++x)
                tn[x] += sign * an[x];
        }
    };

    // Window sums for slice z0, but for its last slice, which the loop adds as it enters.
    const std::int64_t first = std::max<std::int64_t>(z0 - w.rz, 0);
    for (std::int64_t j = first; j < std::min(z0 + w.rz, nz); ++j) {
        entering.start(slice_of(j), mask_of(j));
        for (std::int64_t y = 0; y < ny; ++y) {
            entering.next_row();
            accumulate(entering, static_cast<std::size_t>(y * nx), +1);
        }
    }

    for (std::int64_t z = z0; z < z1; ++z) {
        const std::int64_t in = z + w.rz, gone = z - w.rz - 1;
        const bool has_in = in < nz, has_gone = gone >= first;
        if (has_in)
            entering.start(slice_of(in), mask_of(in));
        if (has_gone)
            leaving.start(slice_of(gone), mask_of(gone));
        const std::int64_t count_z = clipped_count(z, w.rz, nz);
        float* o = out.values.data() + z * nx * ny;
        for (std::int64_t y = 0; y < ny; ++y) {
            const auto row = static_cast<std::size_t>(y * nx);
            if (has_in) {
                entering.next_row();
                accumulate(entering, row, +1);
            }
            if (has_gone) {
                leaving.next_row();
                accumulate(leaving, row, -1);
            }
            const std::int64_t count_yz = clipped_count(y, w.ry, ny) * count_z;
            const std::int64_t *t1 = z1s.data() + row, *t2 = z2s.data() + row;
            float* orow = o + row;
            if constexpr (Masked) {
                const std::int64_t* tn = zns.data() + row;
                for (std::int64_t x = 0; x < nx; ++x)
                    orow[x] = std_from_sums<Wide>(tn[x], t1[x], t2[x]);
            } else {
                for (std::int64_t x = 0; x < nx; ++x)
                    orow[x] = std_from_sums<Wide>(count_yz * count_x[static_cast<std::size_t>(x)],
                                                  t1[x], t2[x]);
            }
        }
    }
}

void check_arguments(const Gray& gray, const BoxWindow& w, const Mask* support) {
    if (w.rx < 0 || w.ry < 0 || w.rz < 0)
        throw std::invalid_argument("local_std: window radii must be non-negative");
    if (support && support->dims != gray.dims)
        throw std::invalid_argument("local_std: the support mask and the scan differ in size");
}

std::int64_t max_window_voxels(const volume::Dims& d, const BoxWindow& w) {
    return std::min<std::int64_t>(w.side_x(), d.nx) * std::min<std::int64_t>(w.side_y(), d.ny) *
           std::min<std::int64_t>(w.side_z(), d.nz);
}

} // namespace

volume::Volume<float> local_std(const Gray& gray, const BoxWindow& w, const Mask* support) {
    check_arguments(gray, w, support);
    volume::Volume<float> out;
    out.dims = gray.dims;
    out.voxel_size_m = gray.voxel_size_m;
    out.values.resize(gray.size());
    if (gray.size() == 0)
        return out;
    const bool wide = max_window_voxels(gray.dims, w) > max_voxels_for_int64;
    const std::int64_t nz = gray.dims.nz;
    // One contiguous slab of slices per thread; each slab pays 2*rz extra 2-D passes to start.
    const std::int64_t slabs = std::min<std::int64_t>(omp_get_max_threads(), nz);
#pragma omp parallel for schedule(static, 1)
    for (std::int64_t s = 0; s < slabs; ++s) {
        const std::int64_t z0 = nz * s / slabs, z1 = nz * (s + 1) / slabs;
        if (support)
            wide ? filter_slab<true, true>(gray, support, w, z0, z1, out)
                 : filter_slab<true, false>(gray, support, w, z0, z1, out);
        else
            wide ? filter_slab<false, true>(gray, support, w, z0, z1, out)
                 : filter_slab<false, false>(gray, support, w, z0, z1, out);
    }
    return out;
}

volume::Volume<float> local_std_naive(const Gray& gray, const BoxWindow& w, const Mask* support) {
    check_arguments(gray, w, support);
    volume::Volume<float> out;
    out.dims = gray.dims;
    out.voxel_size_m = gray.voxel_size_m;
    out.values.resize(gray.size());
    const auto& d = gray.dims;
    const bool wide = max_window_voxels(d, w) > max_voxels_for_int64;
#pragma omp parallel for schedule(static)
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x) {
                std::int64_t n = 0, s1 = 0, s2 = 0;
                for (std::int64_t k = std::max<std::int64_t>(z - w.rz, 0);
                     k <= std::min(z + w.rz, d.nz - 1); ++k)
                    for (std::int64_t j = std::max<std::int64_t>(y - w.ry, 0);
                         j <= std::min(y + w.ry, d.ny - 1); ++j)
                        for (std::int64_t i = std::max<std::int64_t>(x - w.rx, 0);
                             i <= std::min(x + w.rx, d.nx - 1); ++i) {
                            const auto idx = gray.index(i, j, k);
                            if (support && support->values[idx] == 0)
                                continue;
                            const std::int64_t v = gray.values[idx];
                            ++n;
                            s1 += v;
                            s2 += v * v;
                        }
                out(x, y, z) =
                    wide ? std_from_sums<true>(n, s1, s2) : std_from_sums<false>(n, s1, s2);
            }
    return out;
}

} // namespace tomodem::segment
