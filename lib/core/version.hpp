// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace tomodem {

/// The release, MAJOR.MINOR.PATCH: CMakeLists.txt's project VERSION, its one source.
const char* semantic_version();

/// `git describe --long --always --dirty --tags` of the source tree at build time (it names the
/// commit hash), or "unknown" for a build outside git.
const char* git_describe();

} // namespace tomodem
