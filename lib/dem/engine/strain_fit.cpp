// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/engine/strain_fit.hpp"

#include "core/error.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <fmt/format.h>

namespace tomodem::dem::engine {

namespace {

Vec3 centre_of(const std::vector<Vec3>& x0, const std::vector<std::int32_t>& spheres) {
    Vec3 c = Vec3::Zero();
    for (auto i : spheres)
        c += x0[static_cast<std::size_t>(i)];
    return c / std::max<double>(1, static_cast<double>(spheres.size()));
}

Eigen::Matrix3d moment_of(const std::vector<Vec3>& x0, const std::vector<std::int32_t>& spheres,
                          const Vec3& centre) {
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
    for (auto i : spheres) {
        const Vec3 x = x0[static_cast<std::size_t>(i)] - centre;
        moment += x * x.transpose();
    }
    return moment;
}

bool well_posed(std::size_t count, const Eigen::Matrix3d& moment) {
    const double spread = moment.trace();
    return count >= 4 && moment.determinant() > 1e-9 * spread * spread * spread;
}

} // namespace

bool StrainFit::determines_strain(const std::vector<Vec3>& x0,
                                  const std::vector<std::int32_t>& spheres) {
    return well_posed(spheres.size(), moment_of(x0, spheres, centre_of(x0, spheres)));
}

StrainFit::StrainFit(const std::vector<Vec3>& x0, std::vector<std::int32_t> spheres)
    : spheres_(std::move(spheres)), centre_(centre_of(x0, spheres_)) {
    const Eigen::Matrix3d moment = moment_of(x0, spheres_, centre_);
    if (!well_posed(spheres_.size(), moment))
        throw InputError(fmt::format(
            "a strain fit over {} spheres: too few, or too flat, to give a strain tensor",
            spheres_.size()));
    inverse_moment_ = moment.inverse();
}

Eigen::Matrix3d StrainFit::strain(const std::vector<Vec3>& x0, const std::vector<Vec3>& x) const {
    if (spheres_.empty())
        return Eigen::Matrix3d::Zero();
    Vec3 mean_u = Vec3::Zero();
    for (auto i32 : spheres_) {
        const auto i = static_cast<std::size_t>(i32);
        mean_u += x[i] - x0[i];
    }
    mean_u /= static_cast<double>(spheres_.size());
    Eigen::Matrix3d ux = Eigen::Matrix3d::Zero();
    for (auto i32 : spheres_) {
        const auto i = static_cast<std::size_t>(i32);
        ux += (x[i] - x0[i] - mean_u) * (x0[i] - centre_).transpose();
    }
    const Eigen::Matrix3d grad = ux * inverse_moment_;
    return 0.5 * (grad + grad.transpose());
}

} // namespace tomodem::dem::engine
