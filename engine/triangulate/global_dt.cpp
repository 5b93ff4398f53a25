// CGAL Delaunay triangulation of all vertices, with Step 1 marked on the faces.
#include "engine/triangulate/global_dt.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

#include "engine/triangulate/cgal_types.hpp"
#include "engine/triangulate/insert_points.hpp"

namespace peel::detail {
namespace {

using cgal::Delaunay;
using cgal::Kernel;
using cgal::longest_edge_index;

// Builds the triangulation by range insertion (CGAL sorts spatially first).
void build(Delaunay& dt, std::span<const Point> points, std::span<const PointId> vertices) {
    std::vector<cgal::IdPoint> input;
    input.reserve(vertices.size());
    for (PointId id : vertices) input.emplace_back(Kernel::Point_2(points[id].x, points[id].y), id);
    cgal::insert_distinct(dt, input);
}

// Step 1: flags, on both sides, the longest edge of every finite face.
void mark_longest_edges(Delaunay& dt, std::span<const Point> points) {
    for (auto f : dt.finite_face_handles()) {
        const int i = longest_edge_index(f, points);
        f->info().bits |= static_cast<std::uint8_t>(1u << i);
        const auto neighbor = f->neighbor(i);
        neighbor->info().bits |= static_cast<std::uint8_t>(1u << neighbor->index(f));
    }
}

// Scans the star of every vertex into summary and histogram; returns the number of flower vertices.
std::size_t summarize_stars(const Delaunay& dt, std::span<const Point> points, StarSummary& summary,
                            SpacingHistogram& histogram) {
    std::size_t flowers = 0;
    for (auto v : dt.finite_vertex_handles())
        flowers += cgal::scan_star(dt, v, points).store(summary, v->info(), histogram);
    return flowers;
}

}  // namespace

PeeledTriangulation triangulate_and_peel(std::span<const Point> points, std::span<const PointId> vertices,
                                         StarSummary& summary) {
    Delaunay dt;
    build(dt, points, vertices);
    PeeledTriangulation result;
    result.vertex_count = dt.number_of_vertices();
    if (dt.dimension() < 1) return result;
    result.flower_vertices = summarize_stars(dt, points, summary, result.spacing);
    // All points collinear (dimension 1): no triangles, Step 1 removes nothing.
    const bool has_triangles = dt.dimension() == 2;
    if (has_triangles) mark_longest_edges(dt, points);
    result.graph.reserve(dt.number_of_vertices() * 2);
    for (const auto& e : dt.finite_edges()) {
        ++result.delaunay_edges;
        if (!has_triangles || (e.first->info().bits & (1u << e.second)) == 0)
            result.graph.push_back(cgal::edge_of(e.first, e.second));
    }
    return result;
}

std::vector<Edge> triangulate_edges(std::span<const Point> points, std::span<const PointId> vertices) {
    Delaunay dt;
    build(dt, points, vertices);
    std::vector<Edge> edges;
    if (dt.dimension() < 1) return edges;
    for (const auto& e : dt.finite_edges()) edges.push_back(cgal::edge_of(e.first, e.second));
    std::sort(edges.begin(), edges.end());
    return edges;
}

}  // namespace peel::detail
