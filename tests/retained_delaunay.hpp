// The ids the final Steps 1-2 of a reconstruction ran on, and their Delaunay
// edges: the oracle the tests and fuzz_reconstruct check the final edges against.
#pragma once

#include <span>
#include <vector>

#include "peel/delaunay.hpp"
#include "peel/reconstruct.hpp"

namespace peel::testing {

// Marks the ids that are not vertices of the final graph: duplicates and, with μ, the removed points.
inline std::vector<char> skipped_ids(std::size_t n, const Reconstruction& r) {
    std::vector<char> skipped(n, 0);
    for (PointId d : r.duplicates) skipped[d] = 1;
    for (PointId d : r.removed) skipped[d] = 1;
    return skipped;
}

// Marks the ids the final Steps 1-2 did not see: the skipped ids and the outliers (isolated vertices).
inline std::vector<char> unseen_ids(std::size_t n, const Reconstruction& r) {
    std::vector<char> unseen = skipped_ids(n, r);
    for (PointId d : r.outliers) unseen[d] = 1;
    return unseen;
}

// The Delaunay edges of the vertices the final graph was built on (all, or
// without μ's removed points and the outliers), sorted.
inline std::vector<Edge> retained_delaunay_edges(std::span<const Point> points, const Reconstruction& r) {
    if (r.removed.empty() && r.outliers.empty()) return delaunay_edges(points);
    const auto skipped = unseen_ids(points.size(), r);
    std::vector<PointId> ids;
    std::vector<Point> kept;
    for (PointId i = 0; i < points.size(); ++i)
        if (!skipped[i]) {
            ids.push_back(i);
            kept.push_back(points[i]);
        }
    std::vector<Edge> edges = delaunay_edges(kept);
    for (Edge& e : edges) e = Edge{ids[e.a], ids[e.b]};  // ids ascend: the edges stay sorted, a < b
    return edges;
}

}  // namespace peel::testing
