// Step 2 as a join: every vertex names its two shortest G-neighbours, an edge
// survives where both endpoints name each other.
#include "engine/prune/degree_constraint.hpp"

#include <algorithm>
#include <numeric>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace peel::detail {
namespace {

// Calls emit(p, q) for each surviving edge (p, q) with p in [begin, end) and q > p, in order.
template <class Emit>
void for_each_mutual_edge(const ShortestTwo& s, PointId begin, PointId end, Emit&& emit) {
    for (PointId p = begin; p < end; ++p) {
        PointId a = s.first(p), b = s.second(p);
        if (b < a) std::swap(a, b);
        for (PointId q : {a, b})
            if (q != ShortestTwo::kNone && q > p && s.keeps(q, p)) emit(p, q);
    }
}

}  // namespace

// Two passes over chunks of vertices: count each chunk's edges, then write them in place.
std::vector<Edge> mutual_edges(const ShortestTwo& shortest) {
    const std::size_t n = shortest.size();
    const std::size_t chunk = 1 << 16;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    const auto chunk_range = [&](std::size_t c) {
        return std::pair{static_cast<PointId>(c * chunk), static_cast<PointId>(std::min(n, (c + 1) * chunk))};
    };
    std::vector<std::size_t> first(chunks + 1, 0);  // becomes: the first slot of each chunk's edges
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
        const auto [begin, end] = chunk_range(c);
        for_each_mutual_edge(shortest, begin, end, [&](PointId, PointId) { ++first[c + 1]; });
    });
    std::partial_sum(first.begin(), first.end(), first.begin());
    std::vector<Edge> edges(first.back());
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
        const auto [begin, end] = chunk_range(c);
        std::size_t at = first[c];
        for_each_mutual_edge(shortest, begin, end, [&](PointId p, PointId q) { edges[at++] = Edge{p, q}; });
    });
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

}  // namespace peel::detail
