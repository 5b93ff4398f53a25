// The spurious-chain filter (beyond the paper): with many outliers, Steps 1-2
// link outliers into short zig-zag chains. A connected component of the final
// graph is kept when it has at least kMinChainVertices vertices (counted as
// edges + 1) and its mean absolute turning angle is at most kMaxMeanTurn
// radians: a smooth curve sample turns little at each vertex, a chain through
// scattered points about a radian. Curves joined at a junction (ϑ) are one
// component; a short true piece on its own (e.g. at a figure-eight crossing
// that ϑ did not restore) is dropped too, which is why the filter is opt-in.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "peel/curves.hpp"
#include "peel/types.hpp"

namespace peel {

constexpr std::size_t kMinChainVertices = 8;
constexpr double kMaxMeanTurn = 0.5;

// True for every curve the filter drops. The turning angles are summed in
// fixed point, so the verdict does not depend on a curve's start, direction or order.
std::vector<char> spurious_curves(const Curves& curves, std::span<const Point> points);

// The edges minus those walked by the flagged curves (edges sorted; result sorted).
std::vector<Edge> edges_without(std::span<const Edge> edges, const Curves& curves, const std::vector<char>& drop);

// Spurs are tails of at most this many vertices.
constexpr std::size_t kMaxSpurLength = 2;

// A spur candidate: the last vertices of an open curve (its end first) and the
// vertex of degree 2 they hang from.
struct SpurCandidate {
    std::array<PointId, kMaxSpurLength> tail{};
    std::size_t length = 0;
    PointId hub = 0;
};

// The spur candidates of one length: every vertex of degree 1 with the
// length - 1 vertices of degree 2 after it, hanging from a vertex of degree 2.
// An outlier that took a Step-2 edge from a curve sample hangs off the curve like this.
std::vector<SpurCandidate> spur_candidates(std::size_t point_count, std::span<const Edge> edges, std::size_t length);

// The tail vertices (ascending) of the candidates that a smoother curve
// replaces: in `probe` (the edges of a reconstruction without every candidate's
// tail) the hub has degree 2, keeps its other neighbour, and turns less
// towards its new neighbour than it turned towards the tail.
std::vector<PointId> confirmed_spurs(std::span<const Point> points, std::span<const SpurCandidate> candidates,
                                     std::span<const Edge> edges, std::span<const Edge> probe);

}  // namespace peel
