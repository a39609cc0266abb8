// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/output_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace tomodem {

void finish_output(std::ofstream& out, const std::filesystem::path& path) {
    if (out) {
        errno = 0;
        out.close();
    }
    if (!out) {
        const int e = errno;
        throw std::runtime_error("cannot write '" + path.string() + "'" +
                                 (e != 0 ? std::string(": ") + std::strerror(e) : std::string()));
    }
}

} // namespace tomodem
