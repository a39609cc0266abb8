// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "h5/file.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

using namespace tomodem;

TEST(H5File, DatasetsAttributesAndSeriesRoundTrip) {
    const auto path = test::scratch_dir() / "f.h5";
    {
        auto f = h5::File::create(path);
        f.write("/a/b/matrix", std::vector<double>{1, 2, 3, 4, 5, 6}, {2, 3}, "Pa");
        f.write("/ints", std::vector<std::int32_t>{-1, 7});
        f.write("/big", std::vector<float>(10000, 2.5f), "m", true);
        f.set_attribute("/", "name", std::string("tomodem é"));
        f.set_attribute("/a", "scale", 0.25);
        f.set_attribute("/a", "count", std::int64_t{42});
        f.set_attribute("/a", "vector", std::vector<double>{1, 2, 3});
        f.create_series("/history/x", 2, "m");
        f.append_rows("/history/x", {1, 2, 3, 4});
        f.append_rows("/history/x", {5, 6});
    }
    const auto f = h5::File::open_read(path);
    std::vector<std::size_t> dims;
    EXPECT_EQ(f.read<double>("/a/b/matrix", &dims), (std::vector<double>{1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(dims, (std::vector<std::size_t>{2, 3}));
    EXPECT_EQ(f.string_attribute("/a/b/matrix", "unit"), "Pa");
    // Numeric conversion on read: int32 into int64.
    EXPECT_EQ(f.read<std::int64_t>("/ints"), (std::vector<std::int64_t>{-1, 7}));
    EXPECT_EQ(f.read<float>("/big").size(), 10000u);
    EXPECT_EQ(f.string_attribute("/", "name"), "tomodem é");
    EXPECT_DOUBLE_EQ(f.double_attribute("/a", "scale"), 0.25);
    EXPECT_DOUBLE_EQ(f.double_attribute("/a", "count"), 42);
    EXPECT_EQ(f.double_array_attribute("/a", "vector"), (std::vector<double>{1, 2, 3}));
    EXPECT_EQ(f.read<double>("/history/x", &dims), (std::vector<double>{1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(dims, (std::vector<std::size_t>{3, 2}));
    EXPECT_TRUE(f.exists("/a/b"));
    EXPECT_FALSE(f.exists("/a/c/d"));
}

TEST(H5File, ElementTypesAreAsWritten) {
    const auto path = test::scratch_dir() / "t.h5";
    {
        auto f = h5::File::create(path);
        f.write("/f64", std::vector<double>{1});
        f.write("/f32", std::vector<float>{1});
        f.write("/i64", std::vector<std::int64_t>{1});
        f.write("/i32", std::vector<std::int32_t>{1});
        f.write("/u8", std::vector<std::uint8_t>{1});
        f.close();
    }
    const auto f = h5::File::open_read(path);
    const std::vector<std::pair<std::string, h5::File::ElementType>> expected = {
        {"/f64", {"float", 8}},
        {"/f32", {"float", 4}},
        {"/i64", {"int", 8}},
        {"/i32", {"int", 4}},
        {"/u8", {"uint", 1}}};
    for (const auto& [name, type] : expected) {
        const auto stored = f.element_type(name);
        EXPECT_EQ(stored.kind, type.kind) << name;
        EXPECT_EQ(stored.bytes, type.bytes) << name;
    }
    EXPECT_THROW(f.element_type("/none"), InputError);
}

TEST(H5File, ErrorsNameTheFileAndObject) {
    const auto path = test::scratch_dir() / "f.h5";
    h5::File::create(path).write("/floats", std::vector<double>{1.5});
    const auto f = h5::File::open_read(path);
    try {
        f.read<double>("/missing/thing");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("f.h5': missing dataset '/missing/thing'"),
                  std::string::npos);
    }
    EXPECT_THROW(f.read<std::int32_t>("/floats"), InputError);
    EXPECT_THROW(f.string_attribute("/", "nothing"), InputError);
    EXPECT_THROW(h5::File::open_read(path.parent_path() / "absent.h5"), InputError);
}
