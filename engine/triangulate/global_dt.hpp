// The single global Delaunay triangulation and Step 1 on it (DESIGN 2.3-2.4).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "peel/types.hpp"

namespace peel {

// Delaunay edge count and the graph G left by Step 1.
struct PeeledTriangulation {
    std::size_t vertex_count = 0;  // distinct points in the triangulation
    std::size_t delaunay_edges = 0;
    std::vector<Edge> graph;  // Delaunay edges that are the longest edge of no finite triangle
};

// Triangulates the given points and removes the longest edge of every triangle. Where
// several ids share coordinates, the graph names one of them (not necessarily the smallest).
PeeledTriangulation triangulate_and_peel(std::span<const Point> points, std::span<const PointId> vertices);

// All finite Delaunay edges of the given distinct vertices, sorted.
std::vector<Edge> triangulate_edges(std::span<const Point> points, std::span<const PointId> vertices);

}  // namespace peel
