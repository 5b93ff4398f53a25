// Synthetic scenes with ground truth: smooth shapes on a jittered grid of cells,
// sampled uniformly in arc length, plus uniform outliers, shuffled.
//
// Scale: the domain is [0, side]^2 with side = 10 * sqrt(points) (1000 at 10^4
// points), so the point density is constant as the count grows. Shapes sit one
// group per grid cell, inside the cell shrunk by 5 % on each side; the number of
// cells is chosen so that the mean sample spacing is about 1/300 of a cell.
// The lattice kind scales that layout by sigma = 1500 / cell (about 5 grid
// units per sample spacing; at least 0.2, so the integer box holds 4x the
// points) and rounds to integers.
//
// The parts, in the order a scene is made: kinds.hpp (the kinds), layout (the
// grid, with cell_shapes for the contents of each cell and shapes for the curve
// forms), open_ends (the guard that keeps open curve ends apart), sampling (arc
// length, jitter and noise), then sink, lattice and write_points (the points at
// shuffled ids, the integer lattice, the outliers). rng.hpp holds the random
// streams. This file checks the spec and runs the parts.
#include "peel/generate/scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "kinds.hpp"
#include "lattice.hpp"
#include "layout.hpp"
#include "open_ends.hpp"
#include "rng.hpp"
#include "sampling.hpp"
#include "sink.hpp"
#include "write_points.hpp"
#include "peel/errors.hpp"

namespace peel::generate {
namespace {

using detail::CurveSamples;
using detail::IntPointSet;
using detail::Kind;
using detail::kKindNames;
using detail::kNone;
using detail::Layout;
using detail::Rng;
using detail::Sink;

// The kind named by a spec; InvalidOption ("kind") for a name no kind has.
Kind parse_kind(const std::string& name) {
    for (std::size_t i = 0; i < kKindNames.size(); ++i)
        if (kKindNames[i] == name) return static_cast<Kind>(i);
    std::string valid;
    for (const auto k : kKindNames) valid += (valid.empty() ? "" : ", ") + std::string(k);
    throw InvalidOption("kind", name, "unknown scene kind (valid kinds: " + valid + ")",
                        "unknown scene kind '" + name + "' (valid kinds: " + valid + ")");
}

// Throws InvalidOption for the spec field `name` at `value`: "scene <what>, got <value>".
[[noreturn]] void bad_field(const std::string& name, const std::string& value, const std::string& what) {
    throw InvalidOption(name, value, what, "scene " + what + ", got " + value);
}

// Checks the numeric fields of a spec.
void check_spec(const SceneSpec& spec) {
    if (spec.points >= static_cast<std::size_t>(kNone))
        bad_field("points", std::to_string(spec.points), "points must be below " + std::to_string(kNone));
    if (!(spec.outliers >= 0.0 && spec.outliers < 1.0))
        bad_field("outliers", std::to_string(spec.outliers), "outlier fraction must be in [0, 1)");
    if (!(spec.noise >= 0.0) || !std::isfinite(spec.noise))
        bad_field("noise", std::to_string(spec.noise), "noise must be finite and >= 0");
}

// The laid-out, allocated and guarded curves of a spec, with their noise-free samples.
std::pair<Layout, CurveSamples> plan_scene(const SceneSpec& spec, Kind kind) {
    const std::size_t n = spec.points;
    const auto outliers =
        std::min(n, static_cast<std::size_t>(std::llround(spec.outliers * static_cast<double>(n))));
    Rng rng(spec.seed, detail::layout_stream);
    Layout lay = detail::make_layout(kind, std::max<std::size_t>(n, 1), n - outliers, rng);
    const auto block_points = static_cast<std::size_t>(lay.block.k * lay.block.k);
    if (block_points > n - outliers) lay.has_block = false;
    detail::allocate(lay, n - outliers - (lay.has_block ? block_points : 0));
    CurveSamples cs(lay, spec.seed);
    detail::guard_open_ends(lay, cs, spec.seed, rng);
    return {std::move(lay), std::move(cs)};
}

}  // namespace

// The names of the scene kinds, in a stable order.
std::vector<std::string_view> scene_kinds() { return {kKindNames.begin(), kKindNames.end()}; }

// Generates a scene: plan the curves, then write block, curves and outliers at shuffled ids.
Scene generate_scene(const SceneSpec& spec) {
    const Kind kind = parse_kind(spec.kind);
    check_spec(spec);
    auto [lay, cs] = plan_scene(spec, kind);
    Rng shuffle(spec.seed, detail::shuffle_stream);
    Rng outlier_rng(spec.seed, detail::outlier_stream);
    Sink sink(spec.points, shuffle);
    const bool lattice = kind == Kind::lattice;
    IntPointSet taken(lattice ? spec.points : 0);
    if (lattice && lay.has_block) detail::write_block(lay.block, sink, taken);
    detail::write_curves(lay, cs, spec, lattice ? &taken : nullptr, sink);
    cs = CurveSamples{};
    detail::write_outliers(lay, outlier_rng, lattice ? &taken : nullptr, sink);
    return sink.finish();
}

}  // namespace peel::generate
