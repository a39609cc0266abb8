// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Error kinds every tool maps to an exit status (see cli/tool.hpp):
//   InputError -> 2 (bad usage or bad input), any other std::exception -> 1 (failed run).
#include <stdexcept>
#include <string>

namespace tomodem {

/// Bad input: a file that is missing, malformed or inconsistent, or an invalid parameter.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace tomodem
