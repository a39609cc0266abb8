#include "cli/atomic_output.hpp"

#include "core/error.hpp"

#include <string>
#include <system_error>
#include <unistd.h>

namespace tomodem::cli {

namespace fs = std::filesystem;

AtomicOutput::AtomicOutput(fs::path final_path, bool is_directory)
    : final_(std::move(final_path)), is_directory_(is_directory) {
    if (final_.empty())
        throw InputError("empty output path");
    const fs::path dir = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw InputError("cannot write '" + final_.string() + "': directory '" + dir.string() +
                         "' does not exist");
    if (::access(dir.c_str(), W_OK) != 0)
        throw InputError("cannot write '" + final_.string() + "': directory '" + dir.string() +
                         "' is not writable");
    if (!is_directory_ && fs::is_directory(final_, ec))
        throw InputError("cannot write '" + final_.string() + "': it is a directory");
    const std::string stem = final_.stem().string();
    temp_ = dir / ("." + stem + ".tmp-" + std::to_string(::getpid()) + final_.extension().string());
    fs::remove_all(temp_, ec);
    if (is_directory_)
        fs::create_directory(temp_);
}

AtomicOutput::AtomicOutput(AtomicOutput&& other) noexcept
    : final_(std::move(other.final_)), temp_(std::move(other.temp_)),
      is_directory_(other.is_directory_), committed_(other.committed_) {
    other.committed_ = true;
}

AtomicOutput::~AtomicOutput() {
    if (committed_)
        return;
    std::error_code ec;
    fs::remove_all(temp_, ec);
}

void AtomicOutput::commit() {
    std::error_code ec;
    if (!fs::exists(temp_, ec))
        throw std::runtime_error("internal: output '" + final_.string() + "' was never written");
    if (is_directory_)
        fs::remove_all(final_, ec);
    fs::rename(temp_, final_, ec);
    if (ec)
        throw std::runtime_error("cannot move output into place as '" + final_.string() +
                                 "': " + ec.message());
    committed_ = true;
}

} // namespace tomodem::cli
