// Writing the curves and outliers of a scene (see write_points.hpp).
#include "write_points.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace peel::generate::detail {
namespace {

// Writes one curve's samples and its chain of truth edges.
void commit_curve(const Shape& s, const Vec* pts, std::size_t count, Sink& sink, const Vec* clean = nullptr) {
    if (count < min_samples(s)) return;  // collapsed by snapping
    const PointId first = sink.put(pts[0], clean);
    PointId prev = first;
    for (std::size_t i = 1; i < count; ++i) {
        const PointId id = sink.put(pts[i], clean ? clean + i : nullptr);
        sink.link(prev, id);
        prev = id;
    }
    if (is_closed(s.form)) sink.link(prev, first);
    sink.count_curve(s);
}

}  // namespace

// Writes every curve: noise-free samples as they are, or re-sampled with noise; snapped for lattice.
void write_curves(const Layout& lay, CurveSamples& cs, const SceneSpec& spec, IntPointSet* taken,
                  Sink& sink) {
    const double noise = spec.noise * lay.spacing;
    Scratch sc;
    std::vector<Vec> own, clean;
    const bool keep_clean = noise > 0.0 && !taken;  // snapping moves (and drops) samples: no clean twin
    if (keep_clean) sink.keep_clean();
    for (std::size_t k = 0; k < lay.shapes.size(); ++k) {
        std::size_t count = lay.shapes[k].samples;
        if (!cs.has(k)) own.resize(count);
        if (keep_clean) clean.resize(count);
        Vec* pts = cs.has(k) ? cs.data(k) : own.data();
        if (noise > 0.0 || !cs.has(k)) sample_shape(lay.shapes[k], k, spec.seed, noise, sc, pts, keep_clean ? clean.data() : nullptr);
        if (taken) count = snap_samples(pts, count, lay.sigma, *taken);
        commit_curve(lay.shapes[k], pts, count, sink, keep_clean ? clean.data() : nullptr);
    }
}

// Fills the remaining ids with uniform outliers (integer and unoccupied for lattice).
void write_outliers(const Layout& lay, Rng& rng, IntPointSet* taken, Sink& sink) {
    if (!taken) {
        while (sink.used() < sink.size()) sink.put({rng.uniform(0.0, lay.side), rng.uniform(0.0, lay.side)});
        return;
    }
    const auto span = static_cast<std::uint64_t>(std::llround(lay.side * lay.sigma)) + 1;
    while (sink.used() < sink.size()) {
        const auto x = static_cast<std::int64_t>(rng.below(span));
        const auto y = static_cast<std::int64_t>(rng.below(span));
        if (taken->insert(x, y)) sink.put({static_cast<double>(x), static_cast<double>(y)});
    }
}

}  // namespace peel::generate::detail
