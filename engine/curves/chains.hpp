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
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "peel/curves.hpp"
#include "peel/reconstruct.hpp"
#include "peel/types.hpp"

namespace peel::detail {

constexpr std::size_t kMinChainVertices = kChainMinVertices;  // declared in peel/reconstruct.hpp for the help texts
constexpr double kMaxMeanTurn = kChainMaxMeanTurn;

// True for every curve the filter drops. The turning angles are summed in
// fixed point, so the verdict does not depend on a curve's start, direction or order.
std::vector<char> spurious_curves(const Curves& curves, std::span<const Point> points);

// Outlier chains are detected when the curves the filter drops have a median
// edge this many times the median edge of the curves it keeps: Steps 1-2 link
// scattered outliers with edges of the outliers' spacing, while the short or
// bent pieces of a sparse clean drawing have its own spacing (bench/outlier_verdict.py
// measures the ratio on the quality bench's inputs).
constexpr double kOutlierEdgeRatio = kChainOutlierEdgeRatio;

// The median edge of the curves flagged in drop (spurious_curves) over the
// median edge of the others; 0 where either set is empty. Outlier chains are
// detected at kOutlierEdgeRatio or more. Uses only the curves, so every path agrees.
double outlier_edge_ratio(const Curves& curves, std::span<const Point> points, const std::vector<char>& drop);

// True when a path through ids (closed: a cycle) is what spurious_curves drops.
bool spurious_path(std::span<const Point> points, std::span<const PointId> ids, bool closed);

// The edges minus those walked by the flagged curves (edges sorted; result sorted).
std::vector<Edge> edges_without(std::span<const Edge> edges, const Curves& curves, const std::vector<char>& drop);

// The edges (in their order) but the jumps: an edge more than `ratio` times
// longer than every other edge at both its ends. Neighbouring edges of a
// sampled curve differ in length by a bounded factor (the spacing follows the
// local feature size, which changes slowly), so such an edge jumps across a
// gap; an edge with no other edge at either end stays.
std::vector<Edge> edges_without_jumps(std::span<const Point> points, std::span<const Edge> edges, double ratio);

constexpr PointId kNoVertex = std::numeric_limits<PointId>::max();

// Up to two neighbours of a vertex and its degree (saturated at 3).
struct Neighbours {
    std::array<PointId, 2> ids{kNoVertex, kNoVertex};
    std::uint8_t degree = 0;
};

// The neighbours of every vertex of a graph, by id. Every candidate and
// confirmation below reads one of these.
using NeighbourTable = std::vector<Neighbours>;

// The neighbour table of the edges over point_count ids.
NeighbourTable neighbour_table(std::size_t point_count, std::span<const Edge> edges);

// Spurs are tails of at most this many vertices when their edges are as short as the curve's ...
constexpr std::size_t kMaxSpurLength = 2;
// ... and of at most this many when the edges inside the tail are on average
// kLongTailRatio times longer than the edge that attaches it and the hub's other edge.
constexpr std::size_t kMaxLongTail = 32;
constexpr double kLongTailRatio = 2.5;

// A spur candidate: the last vertices of an open curve (its end first) and the
// vertex of degree 2 they hang from.
struct SpurCandidate {
    std::vector<PointId> tail;
    PointId hub = 0;
};

// The spur candidates of one length: every vertex of degree 1 with the
// length - 1 vertices of degree 2 after it, hanging from a vertex of degree 2.
// An outlier that took a Step-2 edge from a curve sample hangs off the curve like this.
std::vector<SpurCandidate> spur_candidates(const NeighbourTable& table, std::size_t length);

// The long-tail candidates: from every vertex of degree 1, the shortest run of
// at least two vertices (at most kMaxLongTail) after which the next two edges
// are both kLongTailRatio times shorter than the run's mean edge, unless the
// run would pass the chain filter as a curve of its own (a path sampled
// coarser). Outliers linked to each other far apart that ended on a curve
// sample hang off it like this.
std::vector<SpurCandidate> long_tail_candidates(std::span<const Point> points, const NeighbourTable& table);

// The vertices (ascending) of the long tails but the vertex that attaches
// each: edges that much longer than the curve's at its end sample nothing of
// it, whether or not the curve goes on without them.
std::vector<PointId> long_edge_runs(std::span<const SpurCandidate> long_tails);

// The tail vertices (ascending) of the candidates (found in the graph
// `before`) that a smoother curve replaces: in `probe` (a reconstruction
// without every candidate's tail) the hub has degree 2, keeps its other
// neighbour, and turns less towards its new neighbour than it turned towards the tail.
std::vector<PointId> confirmed_spurs(std::span<const Point> points, std::span<const SpurCandidate> candidates,
                                     const NeighbourTable& before, const NeighbourTable& probe);

// A detour is at least this much less absolute turning (radians) at a, o, b
// than the curve p-a-b-q turns without o ...
constexpr double kMinDetourGain = 0.2;
// ... and without o the curve turns less than this at each of p, a, b and q.
constexpr double kMaxSmoothTurn = 0.35;

// A detour candidate: a vertex of degree 2 on the curve ... p - a - vertex - b - q ...
struct DetourCandidate {
    PointId vertex = 0, a = 0, b = 0, p = 0, q = 0;
};

// The detour candidates: an outlier within a spacing of a curve between two
// samples a and b takes both their Step-2 edges, and the curve zig-zags
// through it. A vertex is a candidate when it turns one way and a and b the
// other, the curve through p, a, b, q without it is smooth (kMaxSmoothTurn),
// it removes at least kMinDetourGain of absolute turning, and no neighbour
// that is a candidate removes more (ties: the smaller id). Seven distinct
// vertices of degree 2 around it; sorted by vertex.
std::vector<DetourCandidate> detour_candidates(std::span<const Point> points, const NeighbourTable& table);

// The candidates (vertices, ascending) that Steps 1-2 bypass: in `probe` (a
// reconstruction without every candidate) a and b are joined and keep p and q.
std::vector<PointId> confirmed_detours(std::span<const DetourCandidate> candidates, const NeighbourTable& probe);

}  // namespace peel::detail
