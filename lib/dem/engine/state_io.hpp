// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The members of a run's state in one HDF5 group of a checkpoint (io/checkpoint.hpp): every
// array a dataset, every scalar a dataset of one value, stored as held in memory (doubles as
// doubles, no conversion), so a restored state is the saved one bit for bit. A reader that finds
// a member missing or of another size throws InputError naming the file and dataset.
#include "dem/engine/particles.hpp"
#include "h5/file.hpp"

#include <array>
#include <string>
#include <type_traits>
#include <vector>

namespace tomodem::dem::engine {

class StateWriter {
public:
    /// Writes into `group` of `file`, which it creates.
    StateWriter(h5::File& file, std::string group);
    StateWriter group(const std::string& name) const { return {file_, path(name)}; }
    /// For members with writers of their own (history rows): the file and a member's path.
    h5::File& file() const { return file_; }
    std::string path(const std::string& name) const { return group_ + "/" + name; }

    template <class T> void put(const std::string& name, const std::vector<T>& v) const {
        file_.write(path(name), v);
    }
    void put(const std::string& name, const std::vector<Vec3>& v) const;
    template <class T, std::size_t N>
    void put(const std::string& name, const std::array<T, N>& v) const {
        put(name, std::vector<T>(v.begin(), v.end()));
    }
    void put(const std::string& name, const std::string& text) const;
    void put(const std::string& name, double v) const { put(name, std::vector<double>{v}); }
    void put(const std::string& name, bool v) const { put(name, std::vector<std::uint8_t>{v}); }
    template <class T, std::enable_if_t<std::is_integral_v<T>, int> = 0>
    void put(const std::string& name, T v) const {
        put(name, std::vector<std::int64_t>{static_cast<std::int64_t>(v)});
    }

private:
    h5::File& file_;
    std::string group_;
};

class StateReader {
public:
    StateReader(const h5::File& file, std::string group);
    StateReader group(const std::string& name) const { return {file_, path(name)}; }
    bool has(const std::string& name) const { return file_.exists(path(name)); }
    const h5::File& file() const { return file_; }
    std::string path(const std::string& name) const { return group_ + "/" + name; }

    /// `expected`: the number of values the member must have (any if npos).
    template <class T>
    void get(const std::string& name, std::vector<T>& v,
             std::size_t expected = std::string::npos) const {
        v = file_.read<T>(path(name));
        check_size(name, v.size(), expected);
    }
    void get(const std::string& name, std::vector<Vec3>& v,
             std::size_t expected = std::string::npos) const;
    template <class T, std::size_t N> void get(const std::string& name, std::array<T, N>& v) const {
        std::vector<T> values;
        get(name, values, N);
        std::copy(values.begin(), values.end(), v.begin());
    }
    void get(const std::string& name, std::string& text) const;
    void get(const std::string& name, double& v) const { v = one<double>(name); }
    void get(const std::string& name, bool& v) const { v = one<std::uint8_t>(name) != 0; }
    template <class T, std::enable_if_t<std::is_integral_v<T>, int> = 0>
    void get(const std::string& name, T& v) const {
        v = static_cast<T>(one<std::int64_t>(name));
    }

private:
    void check_size(const std::string& name, std::size_t size, std::size_t expected) const;
    template <class T> T one(const std::string& name) const {
        std::vector<T> v;
        get(name, v, 1);
        return v[0];
    }
    const h5::File& file_;
    std::string group_;
};

} // namespace tomodem::dem::engine
