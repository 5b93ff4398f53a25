// Range insertion into a CGAL triangulation that stays fast on collinear input.
// Include only from engine/triangulate/*.cpp, like cgal_types.hpp.
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "engine/triangulate/cgal_types.hpp"

namespace peel::detail::cgal {

// A point and the id it carries into the triangulation.
using IdPoint = std::pair<Kernel::Point_2, PointId>;

// Lexicographic (x, y) order of the points.
inline bool lex_before(const IdPoint& a, const IdPoint& b) { return a.first < b.first; }

// Index of the first point not collinear with the first two, or points.size() if none.
inline std::size_t first_off_line(const std::vector<IdPoint>& points) {
    if (points.size() < 3) return points.size();
    const auto orientation = Kernel().orientation_2_object();
    for (std::size_t i = 2; i < points.size(); ++i)
        if (orientation(points[0].first, points[1].first, points[i].first) != CGAL::COLLINEAR) return i;
    return points.size();
}

// Inserts one point, located from hint, and gives its vertex the id.
inline Delaunay::Vertex_handle insert_one(Delaunay& dt, const IdPoint& p, Delaunay::Face_handle hint = {}) {
    const Delaunay::Vertex_handle v = dt.insert(p.first, hint);
    v->info() = p.second;
    return v;
}

// The lex-smallest vertex of a triangulation of dimension 0 or 1 (its path's lower end).
inline Kernel::Point_2 lower_end(const Delaunay& dt) {
    if (dt.dimension() == 0) return dt.finite_vertices_begin()->point();
    const auto inf = dt.infinite_vertex();
    const auto face = dt.infinite_face();
    const auto other = face->neighbor(1 - face->index(inf));  // the infinite face at the other end
    return std::min(face->vertex(1 - face->index(inf))->point(), other->vertex(1 - other->index(inf))->point());
}

// Inserts collinear points, sorted here, so that each lands beyond an end of
// the path: those below its lower end in descending order, the rest ascending.
inline void insert_along_line(Delaunay& dt, std::vector<IdPoint>& points) {
    std::sort(points.begin(), points.end(), lex_before);
    auto split = points.begin();
    if (dt.dimension() >= 0 && dt.dimension() < 2)
        split = std::lower_bound(points.begin(), points.end(), IdPoint{lower_end(dt), 0}, lex_before);
    Delaunay::Face_handle hint;
    for (auto it = split; it != points.begin();) hint = insert_one(dt, *--it, hint)->face();
    for (auto it = split; it != points.end(); ++it) hint = insert_one(dt, *it, hint)->face();
}

// Inserts points with their ids by CGAL's range insertion; they are distinct
// and not in dt yet (points may be reordered). CGAL locates a point in a
// 1-dimensional triangulation by walking its edges, so collinear points in
// its spatial order take quadratic time (a million: hours). So while dt is
// not 2-dimensional, three non-collinear points go in first; collinear
// points go in along their line.
inline void insert_distinct(Delaunay& dt, std::vector<IdPoint>& points) {
    std::size_t first = 0;
    if (dt.dimension() < 2) {
        const std::size_t off = first_off_line(points);
        if (off == points.size()) return insert_along_line(dt, points);
        insert_one(dt, points[0]);
        insert_one(dt, points[1]);
        insert_one(dt, points[off]);
        points.erase(points.begin() + static_cast<std::ptrdiff_t>(off));
        first = 2;
    }
    dt.insert(points.begin() + static_cast<std::ptrdiff_t>(first), points.end());
}

}  // namespace peel::detail::cgal
