// The single global Delaunay triangulation and Step 1 on it (docs/design.md §3-4).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "engine/triangulate/star_summary.hpp"
#include "peel/types.hpp"

namespace peel::detail {

// Delaunay edge count and the graph G left by Step 1.
struct PeeledTriangulation {
    std::size_t vertex_count = 0;  // distinct points in the triangulation
    std::size_t delaunay_edges = 0;
    std::size_t flower_vertices = 0;  // vertices whose star passes the flower test
    SpacingHistogram spacing;         // shortest-edge lengths, for the noise verdict
    std::vector<Edge> graph;  // Delaunay edges that are the longest edge of no finite triangle
};

// Triangulates the given points, removes the longest edge of every triangle and
// summarises every star into summary (indexed by id, prepared by the caller).
// Where several ids share coordinates, the graph and the summary name one of
// them (not necessarily the smallest).
PeeledTriangulation triangulate_and_peel(std::span<const Point> points, std::span<const PointId> vertices,
                                         StarSummary& summary);

// All finite Delaunay edges of the given distinct vertices, sorted.
std::vector<Edge> triangulate_edges(std::span<const Point> points, std::span<const PointId> vertices);

}  // namespace peel::detail
