// CGAL types and Step 1 helpers shared by the translation units that triangulate.
// Include only from engine/triangulate/*.cpp: CGAL is heavy to compile.
#pragma once

#include <cstdint>
#include <span>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "engine/triangulate/star_summary.hpp"
#include "engine/geometry/edge_order.hpp"

namespace peel::detail::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// Per-face flags; value-initialised (CGAL leaves a plain integer info uninitialised).
struct FaceFlags {
    std::uint8_t bits = 0;
};

using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<PointId, Kernel>;
using FaceBase = CGAL::Triangulation_face_base_with_info_2<FaceFlags, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

// The ids of the endpoints of edge (f, i).
inline Edge edge_of(Delaunay::Face_handle f, int i) {
    return make_edge(f->vertex(Delaunay::cw(i))->info(), f->vertex(Delaunay::ccw(i))->info());
}

// Index (0..2) of the vertex opposite the longest edge of a finite face (Step 1).
inline int longest_edge_index(Delaunay::Face_handle f, std::span<const Point> points) {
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

// The star of vertex v: its finite neighbours, and whether it is on the hull.
inline StarScan scan_star(const Delaunay& dt, Delaunay::Vertex_handle v, std::span<const Point> points) {
    StarScan scan(points, v->info());
    auto n = dt.incident_vertices(v), done = n;
    if (n == nullptr) return scan;  // a lone vertex
    do {
        if (dt.is_infinite(n)) scan.add_infinite();
        else scan.add(n->info());
    } while (++n != done);
    return scan;
}

}  // namespace peel::detail::cgal
