// The lattice kind: integer points, de-duplicated, and the block of all integer
// points of a square.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "layout.hpp"
#include "rng.hpp"
#include "shapes.hpp"
#include "sink.hpp"

namespace peel::generate::detail {

// An open-addressing set of integer points (lattice de-duplication).
class IntPointSet {
public:
    // An empty set with room for the expected number of points.
    explicit IntPointSet(std::size_t expected) {
        std::size_t cap = 16;
        while (cap < expected + expected / 2 + 16) cap *= 2;  // load at most 2/3
        slots_.assign(cap, kEmpty);
        mask_ = cap - 1;
    }

    // Inserts (x, y); false if it was already there.
    bool insert(std::int64_t x, std::int64_t y) {
        const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) |
                                  static_cast<std::uint32_t>(y);
        std::uint64_t h = key;
        for (std::size_t at = splitmix64(h) & mask_;; at = (at + 1) & mask_) {
            if (slots_[at] == key) return false;
            if (slots_[at] == kEmpty) {
                slots_[at] = key;
                return true;
            }
        }
    }

private:
    static constexpr std::uint64_t kEmpty = 0x8000000080000000ull;  // (INT32_MIN, INT32_MIN)
    std::vector<std::uint64_t> slots_;
    std::size_t mask_ = 0;
};

// Rounds samples to the lattice, dropping those that land on an occupied point.
std::size_t snap_samples(Vec* pts, std::size_t count, double sigma, IntPointSet& taken);

// Writes the lattice block (all integer points of a k x k square).
void write_block(const Block& bl, Sink& sink, IntPointSet& taken);

}  // namespace peel::generate::detail
