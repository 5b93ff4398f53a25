// The disc index behind the μ stage: its grid and its kd-tree give the set a
// brute-force closed-disc test gives, on clustered, tiny, huge and far-off input.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "engine/geometry/edge_order.hpp"
#include "engine/noise/point_index.hpp"

using namespace peel;
using namespace peel::detail;  // the engine internals under test

namespace {

// The indices of points within squared distance r2 of q, ascending: the definition.
std::vector<std::uint32_t> brute_within(const std::vector<Point>& points, const Point& q, double r2) {
    std::vector<std::uint32_t> out;
    for (std::uint32_t i = 0; i < points.size(); ++i)
        if (squared_length(q, points[i]) <= r2) out.push_back(i);
    return out;
}

// The index's answer, sorted.
std::vector<std::uint32_t> sorted_within(const PointIndex& index, const Point& q, double r2) {
    std::vector<std::uint32_t> out;
    index.within(q, r2, out);
    std::sort(out.begin(), out.end());
    return out;
}

// Points on a noisy ring plus a lattice with repeated points (exact ties on the disc's rim).
std::vector<Point> test_points(double scale, double offset) {
    std::mt19937_64 random(7);
    std::normal_distribution<double> noise(0.0, 0.02);
    std::vector<Point> points;
    for (int i = 0; i < 3000; ++i) {
        const double t = 6.283185307179586 * i / 3000.0;
        points.push_back({offset + scale * (std::cos(t) + noise(random)), offset + scale * (std::sin(t) + noise(random))});
    }
    for (int x = -5; x <= 5; ++x)
        for (int y = -5; y <= 5; ++y) {
            points.push_back({offset + scale * 0.1 * x, offset + scale * 0.1 * y});
            if ((x + y) % 3 == 0) points.push_back(points.back());
        }
    return points;
}

// Checks every kind of index against the brute force at queries on, near and far from the points.
void check_all_indexes(const std::vector<Point>& points, double scale, double offset) {
    const PointIndex tree(points);
    for (double side : {0.05 * scale, 0.1 * scale, 0.5 * scale}) {
        const PointIndex grid(points, side);
        std::vector<Point> queries(points.begin(), points.begin() + 200);
        queries.push_back({offset, offset});
        queries.push_back({offset + 50 * scale, offset - 80 * scale});  // far outside: no cell near it
        for (const Point& q : queries)
            for (double r : {0.0, 0.1 * scale, 0.2 * scale, 1.0 * scale, 3.0 * scale}) {
                const double r2 = r * r;
                const auto expected = brute_within(points, q, r2);
                CHECK(sorted_within(grid, q, r2) == expected);
                CHECK(sorted_within(tree, q, r2) == expected);
                CHECK(grid.any_within(q, r2) == !expected.empty());
                CHECK(tree.any_within(q, r2) == !expected.empty());
            }
    }
}

}  // namespace

TEST_CASE("point index: the grid and the tree give the closed-disc set", "[noise][index]") {
    check_all_indexes(test_points(1.0, 0.0), 1.0, 0.0);
}

TEST_CASE("point index: tiny and huge coordinates, and offsets far from the origin", "[noise][index]") {
    check_all_indexes(test_points(1e-200, 0.0), 1e-200, 0.0);
    check_all_indexes(test_points(1e150, 0.0), 1e150, 0.0);
    check_all_indexes(test_points(1e-3, 1e8), 1e-3, 1e8);
}

TEST_CASE("point index: a cell side too small for 32-bit cells falls back to the tree", "[noise][index]") {
    const std::vector<Point> points = test_points(1.0, 0.0);
    const PointIndex grid(points, 1e-12);  // cells of 1e-12 over a unit ring: past kCellLimit
    for (std::size_t i = 0; i < 50; ++i)
        CHECK(sorted_within(grid, points[i], 0.01) == brute_within(points, points[i], 0.01));
}

TEST_CASE("point index: an infinite radius finds every point; an empty index none", "[noise][index]") {
    const std::vector<Point> points = test_points(1.0, 0.0);
    const PointIndex grid(points, 0.1);
    CHECK(sorted_within(grid, {0.3, 0.4}, INFINITY).size() == points.size());
    const PointIndex empty(std::vector<Point>{}, 0.1);
    std::vector<std::uint32_t> out;
    empty.within({0.0, 0.0}, 1.0, out);
    CHECK(out.empty());
    CHECK(!empty.any_within({0.0, 0.0}, INFINITY));
}
