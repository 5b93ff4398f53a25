// The in-place radix sort of edges agrees with std::sort on every kind of key set.
#include <algorithm>
#include <random>

#include <catch2/catch.hpp>

#include "engine/prune/edge_sort.hpp"

using namespace peel;
using namespace peel::detail;  // the engine internals under test

namespace {

// Sorts a copy both ways and requires the same sequence.
void require_sorted_like_std(std::vector<Edge> edges) {
    std::vector<Edge> expected = edges;
    std::sort(expected.begin(), expected.end());
    sort_edges(edges);
    REQUIRE(edges == expected);
}

// n edges with a below a_limit and b below b_limit, from a fixed seed.
std::vector<Edge> random_edges(std::size_t n, std::uint32_t a_limit, std::uint32_t b_limit, unsigned seed) {
    std::mt19937 random(seed);
    std::uniform_int_distribution<std::uint32_t> a(0, a_limit - 1), b(0, b_limit - 1);
    std::vector<Edge> edges(n);
    for (Edge& e : edges) e = Edge{a(random), b(random)};
    return edges;
}

}  // namespace

TEST_CASE("sort_edges: empty, one, short runs and all-equal keys") {
    require_sorted_like_std({});
    require_sorted_like_std({Edge{3, 4}});
    require_sorted_like_std({Edge{3, 4}, Edge{1, 9}, Edge{3, 2}});
    require_sorted_like_std(std::vector<Edge>(1000, Edge{7, 8}));
    for (std::size_t n : {2u, 31u, 32u, 33u, 255u, 257u}) require_sorted_like_std(random_edges(n, 50, 50, unsigned(n)));
}

TEST_CASE("sort_edges: dense ids, sparse ids and the whole 32-bit range") {
    require_sorted_like_std(random_edges(200000, 100000, 100000, 1));         // about two edges an id
    require_sorted_like_std(random_edges(100000, 0xffffffffu, 0xffffffffu, 2));  // every bit of both ids
    require_sorted_like_std(random_edges(100000, 1, 0xffffffffu, 3));        // one a: only b differs
    require_sorted_like_std(random_edges(100000, 1000, 4, 4));               // many equal keys
    std::vector<Edge> ends = random_edges(50000, 16, 16, 5);
    for (Edge& e : ends) {
        e.a = e.a ? 0xffffffffu - e.a : 0;
        e.b = e.b ? 0xffffffffu : 0;  // keys at both extremes
    }
    require_sorted_like_std(ends);
}

TEST_CASE("sort_edges: already sorted and reversed input") {
    std::vector<Edge> edges = random_edges(70000, 30000, 30000, 6);
    std::sort(edges.begin(), edges.end());
    require_sorted_like_std(edges);
    std::reverse(edges.begin(), edges.end());
    require_sorted_like_std(edges);
}

TEST_CASE("sort_edges_by_smaller: an id range's edges, from sorted runs, with the range's ends and empty ids") {
    const auto require_like_std = [](std::vector<Edge> edges, PointId first, PointId end) {
        std::vector<Edge> expected = edges;
        std::sort(expected.begin(), expected.end());
        sort_edges_by_smaller(edges, first, end);
        REQUIRE(edges == expected);
    };
    require_like_std({}, 0, 0);
    require_like_std({}, 5, 9);
    require_like_std({Edge{8, 9}, Edge{5, 6}, Edge{8, 8}, Edge{5, 9}, Edge{5, 7}}, 5, 9);  // both ends of [5, 9)
    std::vector<Edge> runs;  // several sorted runs one after another, as a merge slice holds them
    for (unsigned run = 0; run < 6; ++run) {
        std::vector<Edge> part = random_edges(20000, 4096, 0xffffffffu, 10 + run);
        for (Edge& e : part) e.a += 1u << 20;
        std::sort(part.begin(), part.end());
        runs.insert(runs.end(), part.begin(), part.end());
    }
    require_like_std(runs, 1u << 20, (1u << 20) + 4096);
    require_like_std(random_edges(30000, 1000, 3, 16), 0, 1000);  // many equal keys
}
