// Step 2, the degree constraint (docs/design.md §5): an edge of G survives iff it is
// one of the two shortest G-edges at both of its endpoints.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "engine/geometry/edge_order.hpp"
#include "peel/types.hpp"

namespace peel::detail {

// The two shortest G-neighbours of every vertex, by the edge order.
class ShortestTwo {
public:
    static constexpr PointId kNone = std::numeric_limits<PointId>::max();

    explicit ShortestTwo(std::size_t point_count) : first_(point_count, kNone), second_(point_count, kNone) {}

    // Offers G-neighbour q to vertex p.
    void offer(std::span<const Point> points, PointId p, PointId q) {
        const EdgeKey key = edge_key(points[p], points[q]);
        if (first_[p] == kNone || shorter(key, edge_key(points[p], points[first_[p]]))) {
            second_[p] = first_[p];
            first_[p] = q;
        } else if (second_[p] == kNone || shorter(key, edge_key(points[p], points[second_[p]]))) {
            second_[p] = q;
        }
    }

    // Sets p's two shortest G-neighbours at once (from a caller that saw all of p's G-edges).
    void assign(PointId p, PointId first, PointId second) {
        first_[p] = first;
        second_[p] = second;
    }

    // True when q is one of p's two shortest.
    bool keeps(PointId p, PointId q) const { return first_[p] == q || second_[p] == q; }

    PointId first(PointId p) const { return first_[p]; }
    PointId second(PointId p) const { return second_[p]; }
    std::size_t size() const { return first_.size(); }

private:
    std::vector<PointId> first_;
    std::vector<PointId> second_;
};

// The edges kept at both endpoints, sorted.
std::vector<Edge> mutual_edges(const ShortestTwo& shortest);

// Degree of every vertex in the edges, capped at 3 (0, 1, 2, or "a junction").
std::vector<std::uint8_t> capped_degrees(std::size_t point_count, std::span<const Edge> edges);

// Keeps the edges of graph that are among the two shortest at both endpoints; sorted.
std::vector<Edge> apply_degree_constraint(std::span<const Point> points, std::span<const Edge> graph);

}  // namespace peel::detail
