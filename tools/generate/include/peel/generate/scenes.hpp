// Synthetic scenes with ground truth, for tests, the demo and benchmarks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::generate {

// What to generate.
struct SceneSpec {
    std::string kind = "mixed";  // one of scene_kinds()
    std::size_t points = 10000;  // total points, outliers included
    std::uint64_t seed = 1;
    double noise = 0.0;     // half-width of a uniform band around each curve, in mean sample spacings
    double outliers = 0.0;  // fraction of points placed uniformly at random (0 <= f < 1)
};

// A generated point set and the edges of the curves it samples.
struct Scene {
    std::vector<Point> points;  // shuffled: ids carry no curve order
    std::vector<Edge> truth;    // consecutive samples of each true curve, a < b, sorted
    std::vector<Point> clean;   // with noise: the noise-free position of every point (an outlier's own),
                                // so truth over clean is the true curves; empty without noise, and for lattice
    std::size_t closed_curves = 0;
    std::size_t open_curves = 0;
    std::size_t crossings = 0;  // self-intersections of the true curves (figure-eights)
};

// The names of the scene kinds, in a stable order.
std::vector<std::string_view> scene_kinds();

// Generates a scene; deterministic for a given spec. Throws peel::InvalidOption
// (name: the spec field, "kind", "points", "outliers" or "noise") for an unknown
// kind or out-of-range parameters.
Scene generate_scene(const SceneSpec& spec);

}  // namespace peel::generate
