// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "mesh/box_mesher.hpp"
#include "mesh_fixtures.hpp"
#include "packer/jerier_packer.hpp"
#include "packer/packing_stats.hpp"
#include "packer/sizing.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace tomodem;

namespace {

mesh::TetMesh box_mesh(double x, double y, double z, double edge) {
    mesh::BoxMeshOptions o;
    o.box = {{0, 0, 0}, {x, y, z}};
    o.target_edge_m = edge;
    return mesh::mesh_box(o).mesh;
}

const mesh::TetMesh& cube() {
    static const auto m = box_mesh(0.01, 0.01, 0.01, 0.0025);
    return m;
}

packer::PackerOptions ratio_options(const mesh::TetMesh& m, double ratio, int threads = 0) {
    packer::PackerOptions o;
    o.radius = packer::radius_range_from_ratio(mesh::measure_quality(m).edge_mean_m, ratio);
    o.threads = threads;
    return o;
}

const packer::PackResult& cube_packing() {
    static const auto r = packer::pack_jerier(cube(), ratio_options(cube(), 4));
    return r;
}

} // namespace

TEST(RadiusRange, FromRatioFollowsSpherePadder) {
    const auto r = packer::radius_range_from_ratio(0.008, 4);
    EXPECT_NEAR(0.5 * (r.min_m + r.max_m), 0.001, 1e-15); // mean radius = edge / 8
    EXPECT_NEAR(r.max_m / r.min_m, 4, 1e-12);
    EXPECT_THROW(packer::radius_range_from_ratio(0.008, 0.5), InputError);
}

TEST(JerierPacker, SpheresStayInTheRangeInTheBoxAndApart) {
    const auto& r = cube_packing();
    const auto o = ratio_options(cube(), 4);
    const auto st = packer::measure_packing(r.packing);
    ASSERT_GT(st.spheres, 1000u);
    EXPECT_GE(st.radius_min_m, o.radius.min_m * (1 - 1e-9));
    EXPECT_LE(st.radius_max_m, o.radius.max_m * (1 + 1e-12));
    EXPECT_LE(st.max_face_crossing_m, 0.0) << "a sphere crosses a box face";
    EXPECT_LE(st.max_overlap_m, 1e-4 * st.radius_min_m); // Jerier's max_overlap_rate
    EXPECT_EQ(r.origin.size(), st.spheres);
}

TEST(JerierPacker, ReachesJeriersSolidFractionAndIsIsotropic) {
    const auto st = packer::measure_packing(cube_packing().packing);
    EXPECT_GE(st.solid_fraction, 0.60);
    EXPECT_GE(st.solid_fraction_core, st.solid_fraction); // the wall effect only lowers it
    EXPECT_LT(st.fabric_anisotropy, 0.05);
    EXPECT_LT(std::abs(st.cubic_anisotropy), 0.05);
    EXPECT_GT(st.mean_coordination, 4.0); // each sphere was placed touching four
}

TEST(JerierPacker, EveryStageContributes) {
    const auto& r = cube_packing();
    std::map<std::string, std::size_t> added;
    for (const auto& s : r.stages)
        added[s.stage.substr(0, 9)] += s.added;
    for (const char* stage : {"nodes_and", "faces", "tet_centr", "tet_verti", "void_fill"})
        EXPECT_GT(added[stage], 0u) << stage;
    std::array<std::size_t, packer::origin_count> by_origin{};
    for (auto o : r.origin)
        ++by_origin[static_cast<int>(o)];
    for (int k = 0; k < packer::origin_count; ++k)
        EXPECT_GT(by_origin[k], 0u) << packer::origin_name(static_cast<packer::Origin>(k));
    EXPECT_EQ(r.stages.back().added, 0u) << "void filling stops when nothing fits any more";
}

TEST(JerierPacker, IsotropicInAnElongatedBox) {
    // In a cube the wall layers of the three axis pairs cancel in the fabric; in a 1:1:3 box
    // they would not, so this is the test that can fail.
    const auto m = box_mesh(0.006, 0.006, 0.018, 0.002);
    const auto st = packer::measure_packing(packer::pack_jerier(m, ratio_options(m, 4)).packing);
    EXPECT_LT(st.fabric_anisotropy, 0.05);
    EXPECT_GE(st.solid_fraction, 0.60);
}

TEST(JerierPacker, DeterministicWhateverTheThreadCount) {
    const auto one = packer::pack_jerier(cube(), ratio_options(cube(), 4, 1));
    const auto& all = cube_packing();
    EXPECT_EQ(one.packing.position, all.packing.position);
    EXPECT_EQ(one.packing.radius, all.packing.radius);
    const auto two = packer::pack_jerier(cube(), ratio_options(cube(), 4, 2));
    EXPECT_EQ(two.packing.radius, all.packing.radius);
}

TEST(JerierPacker, TheSeedDrawsTheRadiiOfLongEdgeSpheres) {
    // With rmax below edge / 8, edge spheres take rmean + (rmax - rmean) U(0, 1).
    auto o = ratio_options(cube(), 4);
    o.radius = {0.15e-3, 0.25e-3};
    o.seed = 1;
    const auto a = packer::pack_jerier(cube(), o);
    const auto b = packer::pack_jerier(cube(), o);
    o.seed = 2;
    const auto c = packer::pack_jerier(cube(), o);
    EXPECT_EQ(a.packing.radius, b.packing.radius);
    EXPECT_NE(a.packing.radius, c.packing.radius);
}

TEST(JerierPacker, SolidFractionGrowsWithTheRadiusRatio) {
    double previous = 0;
    for (double ratio : {1.0, 2.0, 4.0, 6.0}) {
        const auto st = packer::measure_packing(
            packer::pack_jerier(cube(), ratio_options(cube(), ratio)).packing);
        EXPECT_GT(st.solid_fraction, previous) << "ratio " << ratio;
        EXPECT_LE(st.max_overlap_m, 1e-4 * st.radius_min_m) << "ratio " << ratio;
        EXPECT_LE(st.max_face_crossing_m, 0.0) << "ratio " << ratio;
        previous = st.solid_fraction;
    }
}

TEST(JerierPacker, PacksEvenAHandMadeSixTetrahedronCube) {
    const auto m = test::kuhn_cube(0.01);
    packer::PackerOptions o;
    o.radius = {0.5e-3, 2e-3};
    const auto st = packer::measure_packing(packer::pack_jerier(m, o).packing);
    EXPECT_GT(st.spheres, 50u);
    EXPECT_LE(st.max_overlap_m, 1e-4 * st.radius_min_m);
    EXPECT_LE(st.max_face_crossing_m, 0.0);
}

TEST(JerierPacker, RejectsBadRadiusRanges) {
    auto expect_error = [&](double rmin, double rmax, const std::string& part) {
        packer::PackerOptions o;
        o.radius = {rmin, rmax};
        try {
            packer::pack_jerier(cube(), o);
            ADD_FAILURE() << rmin << " " << rmax;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
        }
    };
    expect_error(2e-4, 1e-4, "rmin = 0.0002 m > rmax = 0.0001 m");
    expect_error(0, 1e-4, "positive");
    expect_error(1e-3, 6e-3, "half the smallest box extent");
    expect_error(1e-7, 1e-6, "limit");
}

TEST(PackToCount, HitsTheWantedNumberOfSpheres) {
    for (double target : {1500.0, 5000.0}) {
        const auto fit = packer::pack_to_count(cube(), ratio_options(cube(), 4), target);
        EXPECT_NEAR(static_cast<double>(fit.result.packing.size()) / target, 1.0, 0.05) << target;
        EXPECT_LE(fit.packings, 8);
    }
}

TEST(Sizing, MeshEdgeForACountInvertsTheCountModel) {
    const packing::Box box{{0, 0, 0}, {0.02, 0.02, 0.02}};
    for (double ratio : {2.0, 4.0, 6.0}) {
        const double l = packer::mean_edge_for_count(box, 9449, ratio);
        EXPECT_NEAR(packer::expected_sphere_count(box, l, ratio), 9449, 1e-6);
    }
    EXPECT_GT(packer::mean_edge_for_count(box, 9449, 4),
              packer::mean_edge_for_count(box, 20000, 4));
}

TEST(Sizing, ModelPredictsTheCountOfAFreshMesh) {
    const packing::Box box{{0, 0, 0}, {0.01, 0.01, 0.01}};
    const double l = packer::mean_edge_for_count(box, 4000, 4);
    const auto m = box_mesh(0.01, 0.01, 0.01, l);
    const auto r = packer::pack_jerier(m, ratio_options(m, 4));
    EXPECT_NEAR(static_cast<double>(r.packing.size()) / 4000, 1.0, 0.10);
}
