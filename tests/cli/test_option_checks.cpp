// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli/option_checks.hpp"

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

using namespace tomodem;

namespace {

/// "" if `value` passes `check` on a double option, else CLI11's message.
std::string parse_with(const CLI::Validator& check, const std::string& value) {
    CLI::App app;
    double x = 0;
    app.add_option("--x", x)->check(check);
    try {
        app.parse({value, "--x"}); // CLI11 takes the arguments in reverse order
        return "";
    } catch (const CLI::ParseError& e) {
        return e.what();
    }
}

} // namespace

TEST(OptionChecks, PositiveTakesFiniteNumbersAboveZeroOnly) {
    for (const char* ok : {"1", "1e-9", "0.5", "3e8", "+2"})
        EXPECT_EQ(parse_with(cli::positive(), ok), "") << ok;
    for (const char* bad : {"0", "-0", "-1", "nan", "NaN", "inf", "-inf", "1,5", "", "1 m"})
        EXPECT_NE(parse_with(cli::positive(), bad).find("must be a finite number > 0"),
                  std::string::npos)
            << bad;
}

TEST(OptionChecks, NonNegativeTakesZero) {
    for (const char* ok : {"0", "-0", "2", "1e300"})
        EXPECT_EQ(parse_with(cli::non_negative(), ok), "") << ok;
    for (const char* bad : {"-1e-300", "-1", "nan", "inf"})
        EXPECT_NE(parse_with(cli::non_negative(), bad).find(">= 0"), std::string::npos) << bad;
}

TEST(OptionChecks, RangeAndFiniteRefuseNaNWhichEveryComparisonLetsThrough) {
    for (const char* ok : {"0", "1", "0.25"})
        EXPECT_EQ(parse_with(cli::in_range(0, 1), ok), "") << ok;
    for (const char* bad : {"nan", "-0.01", "1.01", "inf"})
        EXPECT_NE(parse_with(cli::in_range(0, 1), bad).find("in [0, 1]"), std::string::npos) << bad;
    for (const char* ok : {"-5", "0", "1e10"})
        EXPECT_EQ(parse_with(cli::finite(), ok), "") << ok;
    for (const char* bad : {"nan", "inf", "-inf", "x"})
        EXPECT_NE(parse_with(cli::finite(), bad).find("must be a finite number"), std::string::npos)
            << bad;
}

TEST(OptionChecks, TheMessageNamesTheOptionAndTheValue) {
    const std::string m = parse_with(cli::positive(), "-3");
    EXPECT_NE(m.find("--x"), std::string::npos) << m;
    EXPECT_NE(m.find("'-3'"), std::string::npos) << m;
}
