// The ϑ stage (docs/design.md §6): every vertex of degree 1 after Step 2, with e its
// one edge, proposes its shortest Delaunay edge pk (k not already adjacent)
// when |pk| < ϑ |e|; all proposals are added at once.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "engine/triangulate/star_summary.hpp"
#include "peel/types.hpp"

namespace peel::detail {

// A degree-1 vertex, its one neighbour and the Delaunay edge it would propose.
struct CurveEnd {
    PointId at, neighbor, proposal;  // proposal: ShortestTwo::kNone when the vertex has no other Delaunay edge
};

// The degree-1 vertices of a final edge set (ascending), with their proposals.
std::vector<CurveEnd> curve_ends(std::size_t point_count, std::span<const Edge> edges, const StarSummary& summary);

// True when end's proposal passes the test |pk| < theta |e| (in squared lengths: |pk|^2 < theta^2 |e|^2).
bool proposal_accepted(std::span<const Point> points, const CurveEnd& end, double theta);

// The edges plus the accepted proposals, sorted and unique; `added` counts the new edges.
std::vector<Edge> restore_crossings(std::span<const Point> points, std::span<const Edge> edges,
                                    std::span<const CurveEnd> ends, double theta, std::size_t& added);

// The ends `--theta auto` may join: an end, and its proposal, must lie on a
// real piece of the final graph (one the chain filter keeps: at least
// kMinChainVertices vertices, a mean turn of at most kMaxMeanTurn) or on a
// short piece that bridges real ones (both its ends propose to real pieces:
// the stretch between two close crossings; or two ends of real pieces propose
// to it: a tiny cycle where curves cross). Outliers make short
// zig-zag chains that face each other everywhere; a crossing joins real curves.
std::vector<CurveEnd> ends_of_real_curves(std::span<const Point> points, std::span<const Edge> edges,
                                          std::span<const CurveEnd> ends);

// A ϑ chosen from the data: the smallest value (at most 3) that accepts the
// proposal of every curve end that runs into a gap: one that faces another end
// facing it back, or whose proposal lies straight ahead, both within 3 edge
// lengths (0 when no end does).
double automatic_theta(std::span<const Point> points, std::span<const CurveEnd> ends);

// Vertices of degree 1 and of degree >= 3 in an edge set.
struct DegreeCounts {
    std::size_t ends = 0, junctions = 0;
};
DegreeCounts count_degrees(std::size_t point_count, std::span<const Edge> edges);

}  // namespace peel::detail
