// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The least-squares homogeneous strain of a set of spheres: the displacement gradient G that
// best fits u_i ≈ u_0 + G (X_i − X̄) over their initial positions X_i, symmetrised. It is the
// strain a set of gauges on the spheres measures, free of rigid motions.
#include "dem/engine/particles.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace tomodem::dem::engine {

class StrainFit {
public:
    StrainFit() = default;
    /// Throws InputError unless `determines_strain` holds for the spheres.
    StrainFit(const std::vector<Vec3>& initial_position, std::vector<std::int32_t> spheres);

    /// Whether the spheres determine a strain tensor: four or more, not (nearly) in one plane.
    static bool determines_strain(const std::vector<Vec3>& initial_position,
                                  const std::vector<std::int32_t>& spheres);

    bool empty() const { return spheres_.empty(); }
    std::size_t size() const { return spheres_.size(); }
    const std::vector<std::int32_t>& spheres() const { return spheres_; }

    /// The fitted strain at the current positions (zero for an empty fit).
    Eigen::Matrix3d strain(const std::vector<Vec3>& initial_position,
                           const std::vector<Vec3>& position) const;

private:
    std::vector<std::int32_t> spheres_;
    Vec3 centre_ = Vec3::Zero();
    Eigen::Matrix3d inverse_moment_ = Eigen::Matrix3d::Zero(); // (Σ X Xᵀ)⁻¹
};

} // namespace tomodem::dem::engine
