// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Sums over a parallel loop that do not depend on the thread count: the items are cut into
// chunks of a fixed size, each chunk is summed in item order by one thread into locals and
// stored once, and a total adds the chunks in chunk order. A static schedule over the chunks
// keeps the same items on the same thread every step. (Stores per item into a shared array would
// bounce its cache lines between the cores.)
#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <vector>

namespace tomodem::dem::engine {

class ChunkedSums {
public:
    /// Small enough that two threads get shares within one chunk of each other, large enough that
    /// the chunks' sums cost nothing beside their items.
    static constexpr std::size_t chunk_size = 256;

    ChunkedSums(std::size_t items, std::size_t count)
        : items_(items), count_(count), values_(chunks() * count, 0.0) {}

    std::size_t chunks() const { return (items_ + chunk_size - 1) / chunk_size; }
    std::size_t begin(std::size_t chunk) const { return chunk * chunk_size; }
    std::size_t end(std::size_t chunk) const { return std::min(items_, begin(chunk) + chunk_size); }

    /// The `count` sums of `chunk`, to store its locals into.
    double* of(std::size_t chunk) { return values_.data() + chunk * count_; }
    void store(std::size_t chunk, std::initializer_list<double> sums) {
        std::copy(sums.begin(), sums.end(), of(chunk));
    }

    double total(std::size_t i) const {
        double s = 0;
        for (std::size_t t = i; t < values_.size(); t += count_)
            s += values_[t];
        return s;
    }

private:
    std::size_t items_, count_;
    std::vector<double> values_;
};

} // namespace tomodem::dem::engine
