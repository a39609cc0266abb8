// SPDX-License-Identifier: GPL-3.0-or-later
#include "provenance/provenance.hpp"

#include "core/error.hpp"
#include "core/text.hpp"
#include "core/version.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <fstream>
#include <memory>
#include <openssl/evp.h>

namespace tomodem::provenance {

namespace fs = std::filesystem;

namespace {

std::string to_hex(const unsigned char* bytes, unsigned n) {
    static const char* digits = "0123456789abcdef";
    std::string out(2 * n, '0');
    for (unsigned i = 0; i < n; ++i) {
        out[2 * i] = digits[bytes[i] >> 4];
        out[2 * i + 1] = digits[bytes[i] & 15];
    }
    return out;
}

class Sha256 {
public:
    Sha256() : ctx_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
        if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
            throw std::runtime_error("cannot initialise SHA-256");
    }
    void update(const void* data, std::size_t n) { EVP_DigestUpdate(ctx_.get(), data, n); }
    std::string hex() {
        std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
        unsigned n = 0;
        EVP_DigestFinal_ex(ctx_.get(), md.data(), &n);
        return to_hex(md.data(), n);
    }

private:
    std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx_;
};

} // namespace

std::string sha256_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw InputError("cannot read '" + path.string() + "'");
    Sha256 sha;
    std::vector<char> buffer(1 << 20);
    while (in) {
        in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
        sha.update(buffer.data(), static_cast<std::size_t>(in.gcount()));
    }
    return sha.hex();
}

std::string utc_now_iso8601() {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&now, &tm);
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buffer;
}

std::string shell_join(int argc, const char* const* argv) {
    std::string out;
    for (int i = 0; i < argc; ++i) {
        const std::string arg = argv[i];
        if (i)
            out += ' ';
        const bool plain =
            !arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                                  "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                  "0123456789_-+=./:,@%") == std::string::npos;
        if (plain) {
            out += arg;
            continue;
        }
        out += '\'';
        for (char c : arg)
            out += c == '\'' ? std::string("'\\''") : std::string(1, c);
        out += '\'';
    }
    return out;
}

Provenance Provenance::capture(std::string tool, int argc, const char* const* argv) {
    Provenance p;
    p.tool = std::move(tool);
    p.version = semantic_version();
    p.git = git_describe();
    p.command_line = shell_join(argc, argv);
    p.created_utc = utc_now_iso8601();
    return p;
}

void Provenance::add_input(const fs::path& path) {
    std::error_code ec;
    InputFile f;
    f.path = path.string();
    if (fs::is_directory(path, ec)) {
        std::vector<fs::path> files;
        for (const auto& entry : fs::directory_iterator(path))
            if (entry.is_regular_file())
                files.push_back(entry.path());
        std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
            return natural_less(a.filename().string(), b.filename().string());
        });
        Sha256 sha;
        for (const auto& file : files) {
            const std::string line = file.filename().string() + " " + sha256_file(file) + "\n";
            sha.update(line.data(), line.size());
            f.size_bytes += fs::file_size(file);
        }
        f.sha256 = sha.hex();
    } else if (fs::is_regular_file(path, ec)) {
        f.size_bytes = fs::file_size(path);
        f.sha256 = sha256_file(path);
    } else {
        throw InputError("input '" + path.string() + "' does not exist");
    }
    inputs.push_back(std::move(f));
}

nlohmann::json Provenance::to_json() const {
    nlohmann::json j;
    j["tool"] = tool;
    j["version"] = version;
    j["git"] = git;
    j["command_line"] = command_line;
    j["created_utc"] = created_utc;
    j["inputs"] = nlohmann::json::array();
    for (const auto& f : inputs)
        j["inputs"].push_back(
            {{"path", f.path}, {"size_bytes", f.size_bytes}, {"sha256", f.sha256}});
    return j;
}

} // namespace tomodem::provenance
