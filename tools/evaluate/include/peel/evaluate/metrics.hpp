// Quality of a reconstruction against ground truth: edge matching, curve
// distances and topology. Pure geometry on ids and coordinates (no CGAL).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "peel/types.hpp"

namespace peel::evaluate {

// Edge matching. Edges are unordered id pairs; an edge listed more than once
// (in either orientation) counts once. Points with identical coordinates are
// one vertex (the smallest id, as peel does), so an edge to either twin matches.
struct EdgeScore {
    std::size_t truth = 0;    // distinct truth edges
    std::size_t result = 0;   // distinct result edges
    std::size_t matched = 0;  // edges in both
    double precision = 1.0;   // matched / result (1 when result is empty)
    double recall = 1.0;      // matched / truth (1 when truth is empty)
    double f1 = 1.0;          // harmonic mean of precision and recall (0 when both are 0)
};

// One direction of the curve distance: from samples along one edge set to the
// nearest segment of the other.
struct OneSided {
    double max = 0.0;          // one-sided Hausdorff distance
    double rms = 0.0;          // root mean square, weighted by arc length
    std::size_t samples = 0;
};

// Two-sided curve distances; infinite when one side has no edges and the other has.
struct DistanceScore {
    OneSided result_to_truth;
    OneSided truth_to_result;
    double hausdorff = 0.0;  // max of both directions
    double rms = 0.0;        // RMS over both directions' samples, by arc length
    double spacing = 0.0;    // sample spacing along the edges
    double median_truth_edge = 0.0;
};

// Curve structure of an edge graph, split at vertices of degree != 2 (docs/design.md §8).
struct Topology {
    std::size_t components = 0;  // connected components with at least one edge
    std::size_t closed = 0;      // cycles, and chains that return to their start vertex
    std::size_t open = 0;        // chains between two different ends or junctions
    std::size_t holes = 0;       // closed curves inside an odd number of other closed curves
    std::size_t junctions = 0;   // vertices of degree >= 3
    std::size_t crossings = 0;   // pairs of edges that cross properly (no shared vertex)
};

// Closed curves of the truth followed by the result, against clean positions.
struct RingScore {
    std::size_t rings = 0;      // closed truth curves
    std::size_t recovered = 0;  // followed by exactly one closed result curve
    std::size_t fragments = 0;  // open result curves
    double band = 0.0;          // the largest distance of a truth vertex from its clean position
    double reach = 0.0;         // band + 2 truth spacings: how far a follower may stray
};

// Everything `peel evaluate` reports.
struct Evaluation {
    EdgeScore edges;
    DistanceScore distance;
    Topology truth;
    Topology result;
    std::optional<RingScore> rings;  // with clean positions
    bool edges_scored = true;        // false when the result's vertices are not input points (refined curves)
};

// One curve of an edge graph: a chain between vertices of degree != 2, or a cycle (not repeating its first vertex).
struct Chain {
    std::vector<PointId> ids;
    bool closed = false;
};

// The chains and cycles of an edge graph over point_count vertices.
std::vector<Chain> chains(std::size_t point_count, std::span<const Edge> edges);

// Rings of truth (on points) followed by result curves (on points): a closed
// result curve follows the ring nearest to 8 of its vertices spread along it
// when all 8 are within reach of that one ring and its length is 0.5-2x the ring's.
RingScore score_rings(std::span<const Point> points, std::span<const Edge> truth, std::span<const Edge> result,
                      double reach);

// Maps every id to the smallest id with the same coordinates.
std::vector<PointId> canonical_ids(std::span<const Point> points);

// Canonical, deduplicated, sorted edges; self-loops (after canonicalisation) dropped.
std::vector<Edge> normalized_edges(std::span<const Edge> edges, std::span<const PointId> canonical);

// Edge precision and recall of result against truth (both normalised).
EdgeScore score_edges(std::span<const Edge> truth, std::span<const Edge> result);

// Median Euclidean edge length (0 for no edges).
double median_edge_length(std::span<const Point> points, std::span<const Edge> edges);

// Curve distances between normalised edge sets; spacing 0 picks a quarter of
// the median truth edge length (of the result edges when there is no truth).
DistanceScore score_distance(std::span<const Point> points, std::span<const Edge> truth,
                             std::span<const Edge> result, double spacing = 0.0);

// Closed and open curves, holes, junctions and crossings of an edge graph.
Topology topology(std::span<const Point> points, std::span<const Edge> edges);

// All metrics; ids must be < points.size().
Evaluation score(std::span<const Point> points, std::span<const Edge> truth, std::span<const Edge> result);

// All metrics with the truth on other coordinates: truth edges join the
// points' clean (noise-free) positions, result edges the result points (the
// points themselves, or the vertices of a curve table, refined ones included);
// edges match by id when id_result is given (the result as input id pairs),
// distances, rings and the truth's topology are taken on clean. Throws
// peel::InvalidOption ("clean") when clean and points differ in size.
Evaluation score(std::span<const Point> points, std::span<const Point> clean, std::span<const Edge> truth,
                 std::span<const Point> result_points, std::span<const Edge> result,
                 std::optional<std::span<const Edge>> id_result);

}  // namespace peel::evaluate
