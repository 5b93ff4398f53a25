// CGAL Delaunay triangulation of all vertices, with Step 1 marked on the faces.
#include "engine/triangulate/global_dt.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "peel/edge_order.hpp"

namespace peel {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<PointId, Kernel>;
// Face info: bit i set when the edge opposite vertex i is removed by Step 1.
using FaceBase = CGAL::Triangulation_face_base_with_info_2<std::uint8_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

// Builds the triangulation by range insertion (CGAL sorts spatially first).
void build(Delaunay& dt, std::span<const Point> points, std::span<const PointId> vertices) {
    std::vector<std::pair<Kernel::Point_2, PointId>> input;
    input.reserve(vertices.size());
    for (PointId id : vertices) input.emplace_back(Kernel::Point_2(points[id].x, points[id].y), id);
    dt.insert(input.begin(), input.end());
}

// The ids of the endpoints of edge (f, i).
Edge edge_of(const Delaunay::Edge& e) {
    return make_edge(e.first->vertex(Delaunay::cw(e.second))->info(),
                     e.first->vertex(Delaunay::ccw(e.second))->info());
}

// Index (0..2) of the vertex opposite the longest edge of a finite face.
int longest_edge_index(Delaunay::Face_handle f, std::span<const Point> points) {
    int longest = 0;
    EdgeKey longest_key{};
    for (int i = 0; i < 3; ++i) {
        const EdgeKey key = edge_key(points[f->vertex(Delaunay::cw(i))->info()],
                                     points[f->vertex(Delaunay::ccw(i))->info()]);
        if (i == 0 || shorter(longest_key, key)) {
            longest = i;
            longest_key = key;
        }
    }
    return longest;
}

// Step 1: flags, on both sides, the longest edge of every finite face.
void mark_longest_edges(Delaunay& dt, std::span<const Point> points) {
    for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) f->info() = 0;
    for (auto f : dt.finite_face_handles()) {
        const int i = longest_edge_index(f, points);
        f->info() |= static_cast<std::uint8_t>(1u << i);
        const auto neighbor = f->neighbor(i);
        neighbor->info() |= static_cast<std::uint8_t>(1u << neighbor->index(f));
    }
}

}  // namespace

PeeledTriangulation triangulate_and_peel(std::span<const Point> points, std::span<const PointId> vertices) {
    Delaunay dt;
    build(dt, points, vertices);
    PeeledTriangulation result;
    result.vertex_count = dt.number_of_vertices();
    if (dt.dimension() < 1) return result;
    // All points collinear (dimension 1): no triangles, Step 1 removes nothing.
    const bool has_triangles = dt.dimension() == 2;
    if (has_triangles) mark_longest_edges(dt, points);
    result.graph.reserve(dt.number_of_vertices() * 2);
    for (const auto& e : dt.finite_edges()) {
        ++result.delaunay_edges;
        if (!has_triangles || (e.first->info() & (1u << e.second)) == 0) result.graph.push_back(edge_of(e));
    }
    return result;
}

std::vector<Edge> triangulate_edges(std::span<const Point> points, std::span<const PointId> vertices) {
    Delaunay dt;
    build(dt, points, vertices);
    std::vector<Edge> edges;
    if (dt.dimension() < 1) return edges;
    for (const auto& e : dt.finite_edges()) edges.push_back(edge_of(e));
    std::sort(edges.begin(), edges.end());
    return edges;
}

}  // namespace peel
