// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/engine/state_io.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

namespace tomodem::dem::engine {

StateWriter::StateWriter(h5::File& file, std::string group)
    : file_(file), group_(std::move(group)) {
    file_.create_group(group_);
}

void StateWriter::put(const std::string& name, const std::vector<Vec3>& v) const {
    std::vector<double> flat;
    flat.reserve(3 * v.size());
    for (const auto& x : v)
        flat.insert(flat.end(), {x[0], x[1], x[2]});
    file_.write(path(name), flat, {v.size(), 3});
}

void StateWriter::put(const std::string& name, const std::string& text) const {
    put(name, std::vector<std::uint8_t>(text.begin(), text.end()));
}

StateReader::StateReader(const h5::File& file, std::string group)
    : file_(file), group_(std::move(group)) {}

void StateReader::check_size(const std::string& name, std::size_t size,
                             std::size_t expected) const {
    if (expected != std::string::npos && size != expected)
        throw InputError(fmt::format("{}: dataset '{}' holds {} values where {} are expected",
                                     file_.path(), path(name), size, expected));
}

void StateReader::get(const std::string& name, std::vector<Vec3>& v, std::size_t expected) const {
    std::vector<std::size_t> dims;
    const auto flat = file_.read<double>(path(name), &dims);
    if (dims.size() != 2 || dims[1] != 3)
        throw InputError(
            fmt::format("{}: dataset '{}' is not a list of vectors", file_.path(), path(name)));
    check_size(name, dims[0], expected);
    v.resize(dims[0]);
    for (std::size_t i = 0; i < dims[0]; ++i)
        v[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
}

void StateReader::get(const std::string& name, std::string& text) const {
    std::vector<std::uint8_t> bytes;
    get(name, bytes);
    text.assign(bytes.begin(), bytes.end());
}

} // namespace tomodem::dem::engine
