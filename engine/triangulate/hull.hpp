// The global convex hull, as CGAL's triangulation sees it (collinear hull points included).
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/tile/grid.hpp"

namespace peel::detail {

// The edges of the global convex hull, between positions in the cell bins,
// searchable by edge and by vertex.
class HullEdges {
public:
    explicit HullEdges(std::vector<Edge> edges) : edges_(std::move(edges)) {
        for (const Edge& e : edges_) {
            by_vertex_.push_back({e.a, e.b});
            by_vertex_.push_back({e.b, e.a});
        }
        std::sort(edges_.begin(), edges_.end());
        std::sort(by_vertex_.begin(), by_vertex_.end());
    }
    // True when pq is an edge of the global hull.
    bool contains(PointId p, PointId q) const {
        return std::binary_search(edges_.begin(), edges_.end(), make_edge(p, q));
    }
    // Calls visit(q) for every hull neighbour q of p (none when p is not on the hull).
    template <class Visit>
    void for_each_neighbor(PointId p, Visit visit) const {
        auto it = std::lower_bound(by_vertex_.begin(), by_vertex_.end(), Edge{p, 0});
        for (; it != by_vertex_.end() && it->a == p; ++it) visit(it->b);
    }
    std::size_t size() const { return edges_.size(); }

private:
    std::vector<Edge> edges_;      // sorted, a < b
    std::vector<Edge> by_vertex_;  // (vertex, hull neighbour), sorted
};

// The hull edges of the binned points, as bin positions. Throws NotTileable when all points are collinear.
HullEdges global_hull(const CellBins& bins);

// The hull edges (collinear hull points included) of distinct points, as
// indices into xy. Throws NotTileable when there are fewer than three or all are collinear.
std::vector<Edge> hull_edges_of(std::span<const Point> xy);

// The points' extremes in eight directions (with repeats): the extremes of a
// union are the extremes of its parts' extremes.
std::vector<Point> extreme_points(std::span<const Point> xy);

// True when p lies strictly inside the counter-clockwise convex polygon ring (linear in its size).
bool strictly_inside(std::span<const Point> ring, const Point& p);

// The strictly convex hull of points, counter-clockwise (collinear points left out);
// empty when it has no interior.
std::vector<Point> convex_ring(std::span<const Point> xy);

// True when p lies strictly inside the counter-clockwise strictly convex
// ring, in logarithmic time (a binary search over the fan from ring[0]).
bool strictly_inside_fan(std::span<const Point> ring, const Point& p);

// An axis-aligned box whose corners lie strictly inside a convex ring: a
// point strictly inside the box is strictly inside the ring (convexity), so
// the box answers most interior points with four comparisons.
struct InnerBox {
    double x0 = 1, y0 = 1, x1 = 0, y1 = 0;  // empty by default: contains nothing

    bool contains(const Point& p) const { return p.x > x0 && p.x < x1 && p.y > y0 && p.y < y1; }
};

// A large box strictly inside the counter-clockwise convex ring, of the
// ring's proportions, centred on its bounding box (or, when that centre is
// not inside, on its vertices' mean); empty when none is found.
InnerBox inner_box(std::span<const Point> ring);

}  // namespace peel::detail
