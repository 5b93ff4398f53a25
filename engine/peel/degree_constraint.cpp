// Step 2 as a join: every vertex names its two shortest G-neighbours, an edge
// survives where both endpoints name each other.
#include "engine/peel/degree_constraint.hpp"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace peel {
namespace {

// Appends, in order, the surviving edges (p, q) with p in [begin, end) and q > p.
void mutual_edges_in(const ShortestTwo& s, PointId begin, PointId end, std::vector<Edge>& out) {
    for (PointId p = begin; p < end; ++p) {
        PointId a = s.first(p), b = s.second(p);
        if (b < a) std::swap(a, b);
        for (PointId q : {a, b})
            if (q != ShortestTwo::kNone && q > p && s.keeps(q, p)) out.push_back(Edge{p, q});
    }
}

}  // namespace

std::vector<Edge> mutual_edges(const ShortestTwo& shortest) {
    const std::size_t n = shortest.size();
    const std::size_t chunk = 1 << 16;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    std::vector<std::vector<Edge>> parts(chunks);
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
        mutual_edges_in(shortest, static_cast<PointId>(c * chunk), static_cast<PointId>(std::min(n, (c + 1) * chunk)),
                        parts[c]);
    });
    std::vector<Edge> edges;
    std::size_t total = 0;
    for (const auto& part : parts) total += part.size();
    edges.reserve(total);
    for (const auto& part : parts) edges.insert(edges.end(), part.begin(), part.end());
    return edges;
}

std::vector<Edge> apply_degree_constraint(std::span<const Point> points, std::span<const Edge> graph) {
    ShortestTwo shortest(points.size());
    for (const Edge& e : graph) {
        shortest.offer(points, e.a, e.b);
        shortest.offer(points, e.b, e.a);
    }
    return mutual_edges(shortest);
}

std::vector<std::uint8_t> capped_degrees(std::size_t point_count, std::span<const Edge> edges) {
    std::vector<std::uint8_t> degree(point_count, 0);
    for (const Edge& e : edges) {
        degree[e.a] = static_cast<std::uint8_t>(std::min(degree[e.a] + 1, 3));
        degree[e.b] = static_cast<std::uint8_t>(std::min(degree[e.b] + 1, 3));
    }
    return degree;
}

}  // namespace peel
