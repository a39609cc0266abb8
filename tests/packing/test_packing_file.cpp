// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "h5/file.hpp"
#include "packing/packing.hpp"
#include "test_support.hpp"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <optional>

using namespace tomodem;
using namespace tomodem::packing;
namespace fs = std::filesystem;

namespace {

Packing small_packing() {
    Packing p;
    p.box = {{0, 0, 0}, {1e-2, 2e-2, 3e-2}};
    for (int i = 0; i < 5; ++i)
        p.add({1e-3 * i, 2e-3, 3e-3 + 1e-4 * i}, 5e-4 + 1e-5 * i);
    p.phase = {1, 2, 2, 1, 0};
    p.aggregate_id = {-1, 0, 1, -1, -1};
    return p;
}

/// Writes `p`, then lets `damage` alter the file through the raw HDF5 wrapper.
template <class Damage> fs::path damaged_file(const Packing& p, Damage damage) {
    const auto file = test::scratch_dir() / "p.h5";
    write_packing(file, p, "{}");
    { H5Fclose(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)); }
    damage(file);
    return file;
}

void expect_error(const fs::path& file, const std::string& fragment) {
    try {
        read_packing(file);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}

void rewrite_radius(const fs::path& file, const std::vector<double>& radius) {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "/spheres/radius", H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, radius.data());
    H5Dclose(d);
    H5Fclose(f);
}

} // namespace

TEST(PackingFile, RoundTripKeepsEverything) {
    const auto file = test::scratch_dir() / "p.h5";
    const auto p = small_packing();
    write_packing(file, p, R"({"tool":"test"})");
    const auto q = read_packing(file);
    EXPECT_EQ(q.position, p.position);
    EXPECT_EQ(q.radius, p.radius);
    EXPECT_EQ(q.id, p.id);
    EXPECT_EQ(q.phase, p.phase);
    EXPECT_EQ(q.aggregate_id, p.aggregate_id);
    EXPECT_EQ(q.box.min, p.box.min);
    EXPECT_EQ(q.box.max, p.box.max);
    const auto f = h5::File::open_read(file);
    EXPECT_EQ(f.string_attribute("/", "provenance"), R"({"tool":"test"})");
    EXPECT_EQ(f.string_attribute("/spheres/radius", "unit"), "m");
}

TEST(PackingFile, AggregateIdIsOptional) {
    auto p = small_packing();
    p.aggregate_id.clear();
    const auto file = test::scratch_dir() / "p.h5";
    write_packing(file, p, "{}");
    EXPECT_TRUE(read_packing(file).aggregate_id.empty());
}

TEST(PackingFileErrors, MissingDatasetIsNamed) {
    const auto file = damaged_file(small_packing(), [](const fs::path& f) {
        const hid_t h = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        H5Ldelete(h, "/spheres/radius", H5P_DEFAULT);
        H5Fclose(h);
    });
    expect_error(file, "missing dataset '/spheres/radius'");
}

TEST(PackingFileErrors, NanAndNegativeRadii) {
    auto p = small_packing();
    auto radius = p.radius;
    radius[3] = -1e-3;
    auto file = damaged_file(p, [&](const fs::path& f) { rewrite_radius(f, radius); });
    expect_error(file, "/spheres/radius[3]");
    radius[3] = std::numeric_limits<double>::quiet_NaN();
    file = damaged_file(p, [&](const fs::path& f) { rewrite_radius(f, radius); });
    expect_error(file, "/spheres/radius[3] = nan");
}

TEST(PackingFileErrors, WrongShapesAndUnits) {
    const auto dir = test::scratch_dir();
    {
        auto f = h5::File::create(dir / "shape.h5");
        f.set_attribute("/", "format", std::string(packing_format));
        f.write("/spheres/position", std::vector<double>(8, 0.0), {4, 2}, "m");
        f.write("/spheres/radius", std::vector<double>(4, 1.0), "m");
    }
    expect_error(dir / "shape.h5", "[N][3]");
    {
        auto f = h5::File::create(dir / "mm.h5");
        f.set_attribute("/", "format", std::string(packing_format));
        f.write("/spheres/position", std::vector<double>(3, 0.0), {1, 3}, "mm");
        f.write("/spheres/radius", std::vector<double>(1, 1.0), "mm");
        f.write("/spheres/id", std::vector<std::int64_t>{0});
        f.write("/spheres/phase", std::vector<std::uint8_t>{0});
    }
    expect_error(dir / "mm.h5", "in 'mm', expected 'm'");
}

namespace {

/// A complete packing file whose root length_unit and box units are chosen by the test.
fs::path packing_with_units(const std::optional<std::string>& length_unit,
                            const std::string& box_max_unit = "m") {
    const auto file = test::scratch_dir() / "units.h5";
    auto f = h5::File::create(file);
    f.set_attribute("/", "format", std::string(packing_format));
    f.set_attribute("/", "format_version", packing_format_version);
    if (length_unit)
        f.set_attribute("/", "length_unit", *length_unit);
    f.write("/spheres/position", std::vector<double>{1, 1, 1}, {1, 3}, "m");
    f.write("/spheres/radius", std::vector<double>{0.5}, "m");
    f.write("/spheres/id", std::vector<std::int64_t>{0});
    f.write("/spheres/phase", std::vector<std::uint8_t>{0});
    f.write("/box/min", std::vector<double>{0, 0, 0}, "m");
    f.write("/box/max", std::vector<double>{2, 2, 2}, box_max_unit.c_str());
    return file;
}

} // namespace

TEST(PackingFileErrors, ALengthUnitOtherThanMetresIsNeverIgnored) {
    // A packing written in millimetres read as metres would be a thousand times too large.
    for (const char* unit : {"mm", "um", "cm", "", "metre", "M"})
        expect_error(packing_with_units(std::string(unit)),
                     "length_unit is '" + std::string(unit) + "', expected 'm'");
    expect_error(packing_with_units(std::string("m"), "mm"), "/box/max is in 'mm'");
    // Metres, stated or (files from other writers) left unsaid, are read.
    EXPECT_EQ(read_packing(packing_with_units(std::string("m"))).size(), 1u);
    EXPECT_DOUBLE_EQ(read_packing(packing_with_units(std::nullopt)).box.max[2], 2.0);
}

TEST(PackingFileErrors, DuplicateIdsUnknownPhasesAndEmptyBox) {
    auto p = small_packing();
    p.id[4] = p.id[0];
    EXPECT_THROW(validate(p, "x"), InputError);
    p = small_packing();
    p.phase[1] = 3;
    EXPECT_THROW(validate(p, "x"), InputError);
    p = small_packing();
    p.box.max[1] = p.box.min[1];
    EXPECT_THROW(validate(p, "x"), InputError);
}

TEST(PackingFileErrors, NotHdf5OrNotAPacking) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "text.h5") << "hello";
    expect_error(dir / "text.h5", "is not an HDF5 file");
    h5::File::create(dir / "other.h5").set_attribute("/", "format", std::string("something"));
    expect_error(dir / "other.h5", "not a tomodem packing");
    expect_error(dir / "absent.h5", "does not exist");
}
