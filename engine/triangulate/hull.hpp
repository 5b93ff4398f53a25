// The global convex hull, as CGAL's triangulation sees it (collinear hull points included).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/tile/grid.hpp"

namespace peel {

// The edges of the global convex hull, searchable by edge and by vertex.
class HullEdges {
public:
    // Hull edges given by positions in the cell bins.
    HullEdges(const CellBins& bins, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& position_edges) {
        for (auto [pa, pb] : position_edges) {
            const PointId a = bins.id[pa], b = bins.id[pb];
            edges_.push_back(make_edge(a, b));
            by_vertex_.push_back({a, pb}), by_vertex_.push_back({b, pa});
        }
        std::sort(edges_.begin(), edges_.end());
        std::sort(by_vertex_.begin(), by_vertex_.end());
    }
    // True when pq is an edge of the global hull.
    bool contains(PointId p, PointId q) const {
        return std::binary_search(edges_.begin(), edges_.end(), make_edge(p, q));
    }
    // Calls visit(position) with the bin position of every hull neighbour of p (none off the hull).
    template <class Visit>
    void for_each_neighbor(PointId p, Visit visit) const {
        auto it = std::lower_bound(by_vertex_.begin(), by_vertex_.end(), Edge{p, 0});
        for (; it != by_vertex_.end() && it->a == p; ++it) visit(it->b);
    }
    std::size_t size() const { return edges_.size(); }

private:
    std::vector<Edge> edges_;      // sorted, a < b
    std::vector<Edge> by_vertex_;  // (id, bin position of a hull neighbour), sorted
};

// The hull edges of the binned points. Throws NotTileable when all points are collinear.
HullEdges global_hull(const CellBins& bins);

}  // namespace peel
