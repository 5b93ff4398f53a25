// Sampling the curves of a layout: uniformly in arc length with jitter, and
// with noise across the curve; the noise-free samples the end guard checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "layout.hpp"
#include "rng.hpp"
#include "shapes.hpp"

namespace peel::generate::detail {

// A random stream of its own for each shape, so a shape can be re-sampled alone.
Rng shape_rng(std::uint64_t seed, Stream stream, std::size_t index);

// Reusable buffers for tracing a shape.
struct Scratch {
    std::vector<Vec> verts;
    std::vector<double> cum;
};

// Samples shape `index` uniformly in arc length with jitter (and perpendicular noise) into out.
// clean, if set, receives the noise-free positions.
void sample_shape(const Shape& s, std::size_t index, std::uint64_t seed, double noise, Scratch& sc,
                  Vec* out, Vec* clean = nullptr);

// The noise-free samples of the open curves and their plugs (the end guard's witnesses).
struct CurveSamples {
    static constexpr std::size_t kAbsent = std::numeric_limits<std::size_t>::max();
    std::vector<Vec> pts;
    std::vector<std::size_t> begin;  // samples of shape k start at begin[k], or kAbsent

    CurveSamples() = default;

    // Samples the open groups of a layout.
    CurveSamples(const Layout& lay, std::uint64_t seed);

    // Whether shape k's samples are held.
    bool has(std::size_t k) const { return begin[k] != kAbsent; }

    // The held samples of shape k.
    Vec* data(std::size_t k) { return pts.data() + begin[k]; }
    const Vec* data(std::size_t k) const { return pts.data() + begin[k]; }
};

}  // namespace peel::generate::detail
