// splitmix64's finaliser: a fixed, well-mixed 64-bit permutation (the greedy
// order's hash and the disc grid's table both spread nearby keys with it).
#pragma once

#include <cstdint>

namespace peel::detail {

// The mixed value of z.
inline std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

}  // namespace peel::detail
