// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A stream's buffered data reaches the disk only at flush or close, so a full disk or a file-size
// limit shows there: every writer ends with finish_output instead of trusting the destructor.
#include <filesystem>
#include <fstream>

namespace tomodem {

/// Flushes and closes `out`; throws std::runtime_error naming `path` and the system's reason
/// if that or any earlier write failed.
void finish_output(std::ofstream& out, const std::filesystem::path& path);

} // namespace tomodem
