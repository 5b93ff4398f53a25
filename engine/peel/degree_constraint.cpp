// Step 2 in one pass: each vertex keeps its two shortest incident G-edges.
#include "engine/peel/degree_constraint.hpp"

#include <algorithm>
#include <limits>

#include "peel/edge_order.hpp"

namespace peel {
namespace {

constexpr PointId kNone = std::numeric_limits<PointId>::max();

// The two nearest G-neighbours of every vertex, by the edge order.
struct ShortestTwo {
    std::vector<PointId> first;
    std::vector<PointId> second;

    explicit ShortestTwo(std::size_t n) : first(n, kNone), second(n, kNone) {}

    // Offers neighbour q to vertex p.
    void offer(std::span<const Point> points, PointId p, PointId q) {
        const EdgeKey key = edge_key(points[p], points[q]);
        if (first[p] == kNone || shorter(key, edge_key(points[p], points[first[p]]))) {
            second[p] = first[p];
            first[p] = q;
        } else if (second[p] == kNone || shorter(key, edge_key(points[p], points[second[p]]))) {
            second[p] = q;
        }
    }

    // True when q is one of p's two shortest.
    bool keeps(PointId p, PointId q) const { return first[p] == q || second[p] == q; }
};

}  // namespace

std::vector<Edge> apply_degree_constraint(std::span<const Point> points, std::span<const Edge> graph) {
    ShortestTwo shortest(points.size());
    for (const Edge& e : graph) {
        shortest.offer(points, e.a, e.b);
        shortest.offer(points, e.b, e.a);
    }
    std::vector<Edge> kept;
    kept.reserve(points.size());
    for (const Edge& e : graph)
        if (shortest.keeps(e.a, e.b) && shortest.keeps(e.b, e.a)) kept.push_back(e);
    std::sort(kept.begin(), kept.end());
    return kept;
}

}  // namespace peel
