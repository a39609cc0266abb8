// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/text.hpp"

#include <algorithm>
#include <gtest/gtest.h>

using namespace tomodem;

TEST(NaturalLess, OrdersDigitRunsByValue) {
    std::vector<std::string> names = {"slice_10.tif",  "slice_2.tif", "slice_1.tif",
                                      "slice_002.tif", "a",           "slice_100.tif"};
    std::sort(names.begin(), names.end(),
              [](const std::string& a, const std::string& b) { return natural_less(a, b); });
    // Equal values with different leading zeros keep a strict order (shorter run first).
    EXPECT_EQ(names, (std::vector<std::string>{"a", "slice_1.tif", "slice_2.tif", "slice_002.tif",
                                               "slice_10.tif", "slice_100.tif"}));
}

TEST(NaturalLess, IsAStrictWeakOrder) {
    EXPECT_FALSE(natural_less("x1", "x1"));
    EXPECT_TRUE(natural_less("x", "x1"));
    EXPECT_FALSE(natural_less("x1", "x"));
}

TEST(SplitFields, DropsEmptyFields) {
    const auto f = split_fields("  1.5,, 2\t3 ", ", \t");
    ASSERT_EQ(f.size(), 3u);
    EXPECT_EQ(f[0], "1.5");
    EXPECT_EQ(f[2], "3");
}

TEST(ParseDouble, RejectsTrailingGarbage) {
    double v = 0;
    EXPECT_TRUE(parse_double(" 1e-3 ", v));
    EXPECT_DOUBLE_EQ(v, 1e-3);
    EXPECT_FALSE(parse_double("1.0x", v));
    EXPECT_FALSE(parse_double("", v));
}

TEST(InvalidUtf8Offset, FindsTheFirstByteOutsideUtf8) {
    constexpr auto none = std::string_view::npos;
    EXPECT_EQ(invalid_utf8_offset(""), none);
    EXPECT_EQ(invalid_utf8_offset("sigma_a = 50 # MPa, \xcf\x83 \xe2\x89\xa4 \xf0\x9f\x98\x80"),
              none);
    EXPECT_EQ(invalid_utf8_offset("ab\xff"), 2u);             // never in UTF-8
    EXPECT_EQ(invalid_utf8_offset("a\xc3"), 1u);              // cut short
    EXPECT_EQ(invalid_utf8_offset("a\xc3(b"), 1u);            // not a continuation byte
    EXPECT_EQ(invalid_utf8_offset("\xc0\xaf"), 0u);           // overlong '/'
    EXPECT_EQ(invalid_utf8_offset("\xe0\x80\xaf"), 0u);       // overlong '/'
    EXPECT_EQ(invalid_utf8_offset("x\xed\xa0\x80"), 1u);      // a surrogate
    EXPECT_EQ(invalid_utf8_offset("\xf4\x90\x80\x80"), 0u);   // above U+10FFFF
    EXPECT_EQ(invalid_utf8_offset("\xf4\x8f\xbf\xbf"), none); // U+10FFFF
}
