#include "core/error.hpp"
#include "packing/text_packing.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>

using namespace tomodem;
using namespace tomodem::packing;
namespace fs = std::filesystem;

namespace {

fs::path write_text(const std::string& name, const std::string& content) {
    const auto file = test::scratch_dir() / name;
    std::ofstream(file) << content;
    return file;
}

std::string error_of(const fs::path& file, TextImportOptions o = {}) {
    try {
        read_text_packing(file, o);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(TextPacking, YadeExportWithFormatLine) {
    const auto f = write_text("yade.txt", "#format x_y_z_r\n0 0 0 1\n2.5 0 0 1.5\n");
    const auto p = read_text_packing(f, {});
    ASSERT_EQ(p.size(), 2u);
    EXPECT_DOUBLE_EQ(p.position[1][0], 2.5);
    EXPECT_DOUBLE_EQ(p.radius[1], 1.5);
    // Default box: the spheres' bounding box.
    EXPECT_DOUBLE_EQ(p.box.min[0], -1);
    EXPECT_DOUBLE_EQ(p.box.max[0], 4);
}

TEST(TextPacking, CsvHeaderInAnyOrderAndUnits) {
    const auto f = write_text("p.csv", "radius,z,y,x\n1,3,2,1\n2,6,5,4\n");
    TextImportOptions o;
    o.length_scale = 1e-3;
    const auto p = read_text_packing(f, o);
    ASSERT_EQ(p.size(), 2u);
    EXPECT_DOUBLE_EQ(p.position[1][0], 4e-3);
    EXPECT_DOUBLE_EQ(p.position[1][2], 6e-3);
    EXPECT_DOUBLE_EQ(p.radius[0], 1e-3);
}

TEST(TextPacking, ExportThenImportRoundTripsPositionsRadiiAndBox) {
    Packing p;
    p.box = {{-1e-3, 0, 0}, {1e-2, 1e-2, 1.5e-2}};
    p.add({1.0 / 3.0 * 1e-3, 2e-3, 3e-3}, 1.0 / 7.0 * 1e-3);
    p.add({5e-3, 5e-3, 5e-3}, 2e-4);
    const auto file = test::scratch_dir() / "out.csv";
    write_text_packing(file, p, R"({"tool":"t"})");
    const auto q = read_text_packing(file, {});
    EXPECT_EQ(q.position, p.position);
    EXPECT_EQ(q.radius, p.radius);
    EXPECT_EQ(q.box.min, p.box.min);
    EXPECT_EQ(q.box.max, p.box.max);
}

TEST(TextPackingErrors, EachNamesTheLine) {
    EXPECT_NE(error_of(write_text("a.txt", "0 0 0 1\n0 0 1\n")).find("line 2: expected at least 4"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("b.txt", "0 0 0 1\n0 0 0 -1\n")).find("line 2: radius -1"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("c.txt", "0 0 0 1\n0 x 0 1\n")).find("line 2: 'x'"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("d.txt", "0 0 0 nan\n")).find("line 1"), std::string::npos);
    EXPECT_NE(error_of(write_text("e.txt", "a,b,c,d\n1,2,3,4\n")).find("header does not name"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("f.txt", "# only comments\n")).find("holds no spheres"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("g.txt", "#format x_y_z_r_matId\n0 0 0 1 2\n"))
                  .find("unsupported YADE format"),
              std::string::npos);
}
