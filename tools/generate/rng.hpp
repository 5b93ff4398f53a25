// The scene generator's random numbers: xoshiro256** seeded by splitmix64, in
// independent streams per purpose, identical on every platform. Header-only:
// next() and uniform() run once per sample and stay inline.
#pragma once

#include <array>
#include <cstdint>

namespace peel::generate::detail {

// One splitmix64 step: seeds the generator and hashes keys.
inline std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// xoshiro256**: small, fast and identical on every platform.
class Rng {
public:
    // A generator for one stream of a seed.
    Rng(std::uint64_t seed, std::uint64_t stream) {
        std::uint64_t state = seed ^ (stream * 0xD1B54A32D192ED03ull);
        for (auto& word : s_) word = splitmix64(state);
    }

    // The next 64 random bits.
    std::uint64_t next() {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }

    // Uniform double in [0, 1) from 53 random bits.
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

    // Uniform double in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

    // Unbiased integer in [0, n), n > 0 (Lemire's multiply-and-reject).
    std::uint64_t below(std::uint64_t n) {
        std::uint64_t low = 0;
        std::uint64_t high = mul_high(next(), n, low);
        if (low < n) {
            const std::uint64_t threshold = (0 - n) % n;
            while (low < threshold) high = mul_high(next(), n, low);
        }
        return high;
    }

private:
    // Rotates x left by k bits.
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

    // The high 64 bits of x * y (the low ones into low), portably.
    static std::uint64_t mul_high(std::uint64_t x, std::uint64_t y, std::uint64_t& low) {
        const std::uint64_t x0 = x & 0xFFFFFFFFu, x1 = x >> 32, y0 = y & 0xFFFFFFFFu, y1 = y >> 32;
        const std::uint64_t p00 = x0 * y0, p01 = x0 * y1, p10 = x1 * y0, p11 = x1 * y1;
        const std::uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFu) + (p10 & 0xFFFFFFFFu);
        low = (mid << 32) | (p00 & 0xFFFFFFFFu);
        return p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    }
    std::array<std::uint64_t, 4> s_{};
};

// Independent random streams, so that e.g. noise does not move the layout.
enum Stream : std::uint64_t {
    layout_stream = 1,
    jitter_stream,
    noise_stream,
    outlier_stream,
    shuffle_stream,
};

}  // namespace peel::generate::detail
