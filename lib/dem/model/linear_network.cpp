// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/model/linear_network.hpp"

#include "core/error.hpp"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <stdexcept>

namespace tomodem::dem::model {

using engine::Vec3;

LinearNetwork linear_network(const engine::Particles& p, const ConcreteModel& model) {
    LinearNetwork n;
    n.position = p.position;
    n.radius = p.radius;
    const auto& l = model.list();
    for (std::size_t k = 0; k < l.size(); ++k) {
        if (model.state(k) != link)
            continue;
        n.pairs.emplace_back(l.first[k], l.second[k]);
        n.kn.push_back(model.normal_stiffness(k));
        n.ks.push_back(model.law(model.type(k)).shear_ratio * model.normal_stiffness(k));
    }
    return n;
}

namespace {

Eigen::Matrix3d cross_matrix(const Vec3& v) {
    Eigen::Matrix3d m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
}

} // namespace

StaticResponse clamped_compression(const LinearNetwork& net, const std::vector<std::uint8_t>& clamp,
                                   int axis, double shortening) {
    const std::size_t n = net.position.size();
    bool any_shear = false;
    for (double k : net.ks)
        any_shear = any_shear || k > 0;
    // Without shear springs the rotations carry nothing: they are left out.
    const int per = any_shear ? 6 : 3;
    const auto dof = [&](std::size_t sphere, int component) {
        return static_cast<Eigen::Index>(per * sphere) + component;
    };

    // Element: Δu at the contact point = u_b − u_a + a_a [n]× ω_a + a_b [n]× ω_b, force on b
    // −(K_N n nᵀ + K_S (I − n nᵀ)) Δu; K_e = Bᵀ D B.
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(net.pairs.size() * static_cast<std::size_t>(4 * per * per));
    for (std::size_t k = 0; k < net.pairs.size(); ++k) {
        const auto a = static_cast<std::size_t>(net.pairs[k].first);
        const auto b = static_cast<std::size_t>(net.pairs[k].second);
        const Vec3 d = net.position[b] - net.position[a];
        const double length = d.norm();
        const Vec3 normal = d / length;
        const double arm_a = length * net.radius[a] / (net.radius[a] + net.radius[b]);
        const double arm_b = length - arm_a;
        Eigen::Matrix<double, 3, 12> B = Eigen::Matrix<double, 3, 12>::Zero();
        B.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
        B.block<3, 3>(0, 6) = Eigen::Matrix3d::Identity();
        B.block<3, 3>(0, 3) = arm_a * cross_matrix(normal);
        B.block<3, 3>(0, 9) = arm_b * cross_matrix(normal);
        const Eigen::Matrix3d nn = normal * normal.transpose();
        const Eigen::Matrix3d D = net.kn[k] * nn + net.ks[k] * (Eigen::Matrix3d::Identity() - nn);
        const Eigen::Matrix<double, 12, 12> Ke = B.transpose() * D * B;
        const std::size_t sphere[2] = {a, b};
        for (int i = 0; i < 12; ++i) {
            if (i % 6 >= per)
                continue;
            for (int j = 0; j < 12; ++j) {
                if (j % 6 >= per || Ke(i, j) == 0)
                    continue;
                triplets.emplace_back(dof(sphere[i / 6], i % 6), dof(sphere[j / 6], j % 6),
                                      Ke(i, j));
            }
        }
    }
    const auto total = static_cast<Eigen::Index>(per * n);
    Eigen::SparseMatrix<double> K(total, total);
    K.setFromTriplets(triplets.begin(), triplets.end());

    // Prescribed: the axial displacement of the clamped spheres.
    Eigen::VectorXd prescribed = Eigen::VectorXd::Zero(total);
    std::vector<char> fixed(static_cast<std::size_t>(total), 0);
    std::size_t low = 0, high = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (clamp[i] == engine::free_motion)
            continue;
        fixed[static_cast<std::size_t>(dof(i, axis))] = 1;
        if (clamp[i] == engine::clamped_high) {
            prescribed[dof(i, axis)] = -shortening;
            ++high;
        } else {
            ++low;
        }
    }
    if (low == 0 || high == 0)
        throw InputError("the static compression needs spheres in both clamped layers");
    std::vector<Eigen::Index> free_index(static_cast<std::size_t>(total), -1);
    Eigen::Index free_count = 0;
    for (Eigen::Index i = 0; i < total; ++i)
        if (!fixed[static_cast<std::size_t>(i)])
            free_index[static_cast<std::size_t>(i)] = free_count++;

    const Eigen::VectorXd load = -(K * prescribed);
    std::vector<Eigen::Triplet<double>> reduced;
    reduced.reserve(static_cast<std::size_t>(K.nonZeros()));
    double diagonal = 0;
    for (Eigen::Index c = 0; c < K.outerSize(); ++c)
        for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) {
            const auto r = free_index[static_cast<std::size_t>(it.row())];
            const auto cc = free_index[static_cast<std::size_t>(it.col())];
            if (r >= 0 && cc >= 0)
                reduced.emplace_back(r, cc, it.value());
            if (it.row() == it.col())
                diagonal += it.value();
        }
    // The lateral rigid motions (and unlinked spheres) have no stiffness: a spring of 1e-12 of
    // the mean diagonal on every free degree of freedom pins them without loading anything.
    const double pin = 1e-12 * diagonal / static_cast<double>(total);
    for (Eigen::Index i = 0; i < free_count; ++i)
        reduced.emplace_back(i, i, pin);
    Eigen::SparseMatrix<double> Kff(free_count, free_count);
    Kff.setFromTriplets(reduced.begin(), reduced.end());
    Eigen::VectorXd rhs(free_count);
    for (Eigen::Index i = 0; i < total; ++i)
        if (free_index[static_cast<std::size_t>(i)] >= 0)
            rhs[free_index[static_cast<std::size_t>(i)]] = load[i];
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(Kff);
    if (solver.info() != Eigen::Success)
        throw std::runtime_error("the static link network could not be factorised");
    const Eigen::VectorXd uf = solver.solve(rhs);

    Eigen::VectorXd u = prescribed;
    for (Eigen::Index i = 0; i < total; ++i)
        if (free_index[static_cast<std::size_t>(i)] >= 0)
            u[i] = uf[free_index[static_cast<std::size_t>(i)]];
    const Eigen::VectorXd f = K * u;
    StaticResponse r;
    r.displacement.resize(n);
    r.rotation.assign(n, Vec3::Zero());
    for (std::size_t i = 0; i < n; ++i) {
        r.displacement[i] = u.segment<3>(dof(i, 0));
        if (per == 6)
            r.rotation[i] = u.segment<3>(dof(i, 3));
        if (clamp[i] == engine::clamped_high)
            r.axial_force -= f[dof(i, axis)];
    }
    return r;
}

} // namespace tomodem::dem::model
