// The spurious-chain filter (beyond the paper): with many outliers, Steps 1-2
// link outliers into short zig-zag chains. A connected component of the final
// graph is kept when it has at least kMinChainVertices vertices (counted as
// edges + 1) and its mean absolute turning angle is at most kMaxMeanTurn
// radians: a smooth curve sample turns little at each vertex, a chain through
// scattered points about a radian. Curves joined at a junction (ϑ) are one
// component; a short true piece on its own (e.g. at a figure-eight crossing
// that ϑ did not restore) is dropped too, which is why the filter is opt-in.
#pragma once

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

// A curve end (a vertex of degree 1) and its one neighbour.
struct EndAndNeighbour {
    PointId end = 0, neighbour = 0;
};

// Spur candidates: the vertices of degree 1 whose neighbour has degree 2, by end id.
// An outlier that took a Step-2 edge from a curve sample hangs off the curve like this.
std::vector<EndAndNeighbour> spur_candidates(std::size_t point_count, std::span<const Edge> edges);

// The candidate ends that a smoother curve replaces: in `probe` (the edges of a
// reconstruction without the candidates) the end's neighbour has degree 2 and
// turns less towards its new neighbour than it turned towards the end (ascending).
std::vector<PointId> confirmed_spurs(std::span<const Point> points, std::span<const EndAndNeighbour> candidates,
                                     std::span<const Edge> edges, std::span<const Edge> probe);

}  // namespace peel
