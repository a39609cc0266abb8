#pragma once

namespace tomodem {

/// `git describe` of the source tree at build time (or "<project version>-nogit").
const char* version_string();

} // namespace tomodem
