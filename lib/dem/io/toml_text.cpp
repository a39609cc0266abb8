// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/io/toml_text.hpp"

#include "core/error.hpp"
#include "core/text.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <sstream>

namespace tomodem::dem::io {

namespace {

/// toml11 parses nested arrays and inline tables recursively: a deeply nested value would
/// overflow the stack, so nesting beyond any scene's is refused before parsing.
void check_nesting(const std::string& text, const std::string& file) {
    constexpr int max_depth = 32;
    int depth = 0, line = 1;
    char quote = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n')
            ++line;
        if (quote) {
            if (c == '\\' && quote == '"')
                ++i;
            else if (c == quote)
                quote = 0;
            continue;
        }
        if (c == '#') {
            while (i + 1 < text.size() && text[i + 1] != '\n')
                ++i;
        } else if (c == '"' || c == '\'') {
            quote = c;
        } else if (c == '[' || c == '{') {
            if (++depth > max_depth)
                throw InputError(fmt::format("{}:{}: arrays or tables nested deeper than {}", file,
                                             line, max_depth));
        } else if (c == ']' || c == '}') {
            depth = std::max(0, depth - 1);
        }
    }
}

/// TOML is UTF-8, and toml11 reads past its buffer when it reports some invalid sequences (in
/// a literal string, for one), so text that is not UTF-8 is refused before parsing.
void check_utf8(const std::string& text, const std::string& file) {
    const std::size_t at = invalid_utf8_offset(text);
    if (at != std::string::npos)
        throw InputError(fmt::format("{}:{}: not UTF-8 text (byte {})", file,
                                     1 + std::count(text.begin(), text.begin() + at, '\n'),
                                     at + 1));
}

} // namespace

toml::value parse_toml(const std::string& text, const std::string& file) {
    check_utf8(text, file);
    check_nesting(text, file);
    try {
        std::istringstream in(text);
        return toml::parse(in, file);
    } catch (const toml::exception& e) {
        std::string what = e.what();
        what = what.substr(0, what.find('\n'));
        if (what.rfind("[error] ", 0) == 0)
            what = what.substr(8);
        throw InputError(fmt::format("{}:{}: {}", file, e.location().line(), what));
    }
}

} // namespace tomodem::dem::io
