// Measures of assembled curves and their grouping into polygons.
#include <cmath>

#include "peel/curves.hpp"

namespace peel {

double ring_area2(std::span<const PointId> ring, std::span<const Point> points) {
    double twice_area = 0.0;
    // Relative to the first vertex: keeps precision for far-off coordinates.
    const Point origin = points[ring[0]];
    for (std::size_t i = 1; i + 1 < ring.size(); ++i) {
        const Point& p = points[ring[i]];
        const Point& q = points[ring[i + 1]];
        twice_area += (p.x - origin.x) * (q.y - origin.y) - (q.x - origin.x) * (p.y - origin.y);
    }
    return twice_area;
}

double path_length(std::span<const PointId> ids, std::span<const Point> points, bool closed) {
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < ids.size(); ++i)
        length += std::hypot(points[ids[i + 1]].x - points[ids[i]].x, points[ids[i + 1]].y - points[ids[i]].y);
    if (closed && ids.size() > 2)
        length += std::hypot(points[ids.front()].x - points[ids.back()].x,
                             points[ids.front()].y - points[ids.back()].y);
    return length;
}

double signed_area2(const Curves& curves, std::size_t c, std::span<const Point> points) {
    return ring_area2(curves.vertices(c), points);
}

double curve_length(const Curves& curves, std::size_t c, std::span<const Point> points) {
    return path_length(curves.vertices(c), points, curves.info[c].kind == CurveKind::closed);
}

std::vector<Polygon> polygons_of(const Curves& curves) {
    std::vector<Polygon> polygons;
    std::vector<std::size_t> polygon_of_curve(curves.size(), 0);
    for (std::size_t c = 0; c < curves.size(); ++c) {
        const CurveInfo& info = curves.info[c];
        if (info.kind != CurveKind::closed || info.depth % 2 != 0) continue;
        polygon_of_curve[c] = polygons.size();
        polygons.push_back(Polygon{c, {}});
    }
    for (std::size_t c = 0; c < curves.size(); ++c) {
        const CurveInfo& info = curves.info[c];
        if (info.kind == CurveKind::closed && info.depth % 2 == 1)
            polygons[polygon_of_curve[static_cast<std::size_t>(info.parent)]].holes.push_back(c);
    }
    return polygons;
}

}  // namespace peel
