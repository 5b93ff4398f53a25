// Sampling the curves of a layout (see sampling.hpp).
#include "sampling.hpp"

#include <algorithm>
#include <cmath>

namespace peel::generate::detail {
namespace {

constexpr int kTable = 512;        // polyline segments per shape when sampling
constexpr double kJitter = 0.25;   // along-curve jitter, in spacings

// Wraps (closed) or clamps (open) an arc-length position into [0, length].
double fold(double at, double length, bool closed) {
    return closed ? at - length * std::floor(at / length) : std::clamp(at, 0.0, length);
}

// Whether shape k is an open curve or the plug of one (the shapes the end guard moves).
bool in_open_group(const std::vector<Shape>& shapes, std::size_t k) {
    return !is_closed(shapes[k].form) || (k > 0 && shapes[k - 1].plugged);
}

}  // namespace

// A random stream of its own for each shape, so a shape can be re-sampled alone.
Rng shape_rng(std::uint64_t seed, Stream stream, std::size_t index) {
    return Rng(seed, (static_cast<std::uint64_t>(stream) << 40) + index);
}

// Samples shape `index` uniformly in arc length with jitter (and perpendicular noise) into out.
// clean, if set, receives the noise-free positions.
void sample_shape(const Shape& s, std::size_t index, std::uint64_t seed, double noise, Scratch& sc,
                  Vec* out, Vec* clean) {
    trace(s, kTable, sc.verts, sc.cum);
    Rng jitter = shape_rng(seed, jitter_stream, index);
    Rng wobble = shape_rng(seed, noise_stream, index);
    const std::vector<double>& cum = sc.cum;
    const double length = cum[kTable];
    const double step = length / static_cast<double>(s.samples);
    const bool closed = is_closed(s.form);
    const double start = closed ? jitter.uniform() : 0.5;
    int seg = 0;  // walks forward; positions only fall back after a wrap
    for (std::size_t i = 0; i < s.samples; ++i) {
        const double slot = static_cast<double>(i) + start + jitter.uniform(-kJitter, kJitter);
        const double at = fold(slot * step, length, closed);
        if (at < cum[seg]) seg = 0;
        while (seg < kTable - 1 && cum[seg + 1] <= at) ++seg;
        const double run = cum[seg + 1] - cum[seg];
        const double frac = run > 0.0 ? std::min(1.0, (at - cum[seg]) / run) : 0.0;
        Vec p = local_point(s, (seg + frac) / kTable);
        if (clean) clean[i] = place(s, p);
        if (noise > 0.0) {
            const Vec d = sc.verts[seg + 1] - sc.verts[seg];
            const double len = std::sqrt(norm2(d));
            if (len > 0.0) p = p + Vec{-d.y / len, d.x / len} * (noise * wobble.uniform(-1.0, 1.0));
        }
        out[i] = place(s, p);
    }
}

// Each open group gets its place in pts, then its noise-free samples.
CurveSamples::CurveSamples(const Layout& lay, std::uint64_t seed) : begin(lay.shapes.size(), kAbsent) {
    std::size_t total = 0;
    for (std::size_t k = 0; k < lay.shapes.size(); ++k) {
        if (!in_open_group(lay.shapes, k)) continue;
        begin[k] = total;
        total += lay.shapes[k].samples;
    }
    pts.resize(total);
    Scratch sc;
    for (std::size_t k = 0; k < lay.shapes.size(); ++k)
        if (has(k)) sample_shape(lay.shapes[k], k, seed, 0.0, sc, &pts[begin[k]]);
}

}  // namespace peel::generate::detail
