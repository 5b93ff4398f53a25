// The tiles' flat-array triangulation is CGAL's Delaunay triangulation: the
// same edges for every insertion order on degenerate and generated inputs,
// with its topology verified after every insertion on the small ones.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <catch2/catch.hpp>

#include "engine/geometry/orientation.hpp"
#include "engine/triangulate/tile_triangulation.hpp"
#include "peel/delaunay.hpp"
#include "peel/generate/scenes.hpp"
#include "test_support.hpp"

using namespace peel;
using namespace peel::detail;  // the engine internals under test

namespace {

// The finite edges of a tile triangulation, by the infos (input indices), sorted.
std::vector<Edge> edges_of(const TileTriangulation& dt) {
    std::vector<Edge> edges;
    for (TileTriangulation::FaceIndex f = 0; f < dt.faces(); ++f)
        for (int i = 0; i < 3; ++i) {
            const auto a = dt.vertex(f, TileTriangulation::ccw(i)), b = dt.vertex(f, TileTriangulation::cw(i));
            if (a != TileTriangulation::kInfinite && b != TileTriangulation::kInfinite && a < b)
                edges.push_back(make_edge(dt.info(a), dt.info(b)));
        }
    std::sort(edges.begin(), edges.end());
    return edges;
}

// Inserts the points in the given order (verifying the topology after each
// insertion when asked) and requires CGAL's Delaunay edges.
// The filter's per-call range check is skipped where every coordinate allows
// it, as the tiles do.
void require_cgal_edges(const std::vector<Point>& points, const std::vector<PointId>& order, bool verify_each) {
    TileTriangulation dt;
    dt.assume_safe_range(std::all_of(points.begin(), points.end(),
                                     [](const Point& p) { return in_filter_range(p.x) && in_filter_range(p.y); }));
    for (PointId k : order) {
        dt.insert(points[k], k);
        if (verify_each) dt.verify();
    }
    dt.verify();
    REQUIRE(dt.dimension() == 2);
    REQUIRE(edges_of(dt) == delaunay_edges(points));
}

// Requires CGAL's edges for input order, reversed, lexicographic and two shuffles.
void require_cgal_edges_in_every_order(const std::vector<Point>& points) {
    const bool small = points.size() <= 400;
    std::vector<PointId> order(points.size());
    std::iota(order.begin(), order.end(), PointId{0});
    require_cgal_edges(points, order, small);
    std::reverse(order.begin(), order.end());
    require_cgal_edges(points, order, small);
    std::sort(order.begin(), order.end(), [&](PointId a, PointId b) {
        return points[a].x != points[b].x ? points[a].x < points[b].x : points[a].y < points[b].y;
    });
    require_cgal_edges(points, order, small);
    for (unsigned seed : {1u, 2u}) {
        std::shuffle(order.begin(), order.end(), std::mt19937(seed));
        require_cgal_edges(points, order, small);
    }
}

std::vector<Point> lattice(int nx, int ny, double step, Point origin = {}) {
    std::vector<Point> points;
    for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) points.push_back(Point{origin.x + x * step, origin.y + y * step});
    return points;
}

}  // namespace

TEST_CASE("tile triangulation: integer lattices (cocircular everywhere, equal lengths)", "[tile_triangulation]") {
    require_cgal_edges_in_every_order(lattice(17, 13, 1.0));
    require_cgal_edges_in_every_order(lattice(60, 45, 1.0, {-30, 7}));
}

TEST_CASE("tile triangulation: collinear runs first, and collinear hull edges", "[tile_triangulation]") {
    std::vector<Point> points;
    for (int k = 0; k < 40; ++k) points.push_back(Point{double(k), 2.0 * k});  // one line: dimension 1 for 40 inserts
    points.push_back(Point{5.0, -3.0});
    for (int k = 0; k < 30; ++k) points.push_back(Point{double(k % 7), double(k / 7) + 0.5});
    require_cgal_edges_in_every_order(points);
    std::vector<Point> square;  // many points on each side of a square, a few inside
    for (int k = 0; k < 25; ++k) {
        square.push_back(Point{double(k), 0});
        square.push_back(Point{25, double(k)});
        square.push_back(Point{25.0 - k, 25});
        square.push_back(Point{0, 25.0 - k});
    }
    for (int k = 0; k < 12; ++k) square.push_back(Point{3.0 + 1.5 * k, 12.0 + (k % 3)});
    require_cgal_edges_in_every_order(square);
}

TEST_CASE("tile triangulation: cocircular points and their centre", "[tile_triangulation]") {
    std::vector<Point> points;
    for (int k = 0; k < 8; ++k) {  // the 8 lattice points at distance 5 from the origin, and more at 25
        const double a = k < 4 ? 3 : 4, b = k < 4 ? 4 : 3;
        points.push_back(Point{(k & 1) ? a : -a, (k & 2) ? b : -b});
    }
    for (const Point& p : {Point{5, 0}, Point{0, 5}, Point{-5, 0}, Point{0, -5}, Point{0, 0}}) points.push_back(p);
    for (const Point& p : {Point{7, 24}, Point{-24, 7}, Point{15, -20}, Point{-20, -15}, Point{25, 0}}) points.push_back(p);
    require_cgal_edges_in_every_order(points);
}

TEST_CASE("tile triangulation: generated scenes, tiny and huge coordinates", "[tile_triangulation]") {
    for (auto kind : generate::scene_kinds()) {
        INFO(kind);
        std::vector<Point> points = testing::scene(kind.data(), 3000, 4);
        std::sort(points.begin(), points.end(), [](const Point& a, const Point& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
        points.erase(std::unique(points.begin(), points.end()), points.end());  // the triangulation takes distinct points
        require_cgal_edges_in_every_order(points);
    }
    for (double scale : {0x1p-185, 0x1p240, 1e-300, 1e-160, 1e160, 1e300}) {  // the first two inside the filter's safe range
        INFO(scale);
        std::vector<Point> points = lattice(12, 9, scale);
        std::mt19937 random(7);
        for (int k = 0; k < 80; ++k)
            points.push_back(Point{std::ldexp(double(random() % 4096), -9) * scale, std::ldexp(double(random() % 4096), -9) * scale});
        std::sort(points.begin(), points.end(), [](const Point& a, const Point& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
        points.erase(std::unique(points.begin(), points.end()), points.end());
        require_cgal_edges_in_every_order(points);
    }
}

TEST_CASE("in_filter_range: coordinates whose differences keep the in-circle filter's premise", "[tile_triangulation]") {
    CHECK(in_filter_range(0.0));
    CHECK(in_filter_range(-0.0));
    CHECK(in_filter_range(0x1p-197));
    CHECK(in_filter_range(-0x1p249));
    CHECK_FALSE(in_filter_range(std::nextafter(0x1p-197, 0.0)));
    CHECK_FALSE(in_filter_range(std::nextafter(0x1p249, INFINITY)));
    CHECK_FALSE(in_filter_range(std::numeric_limits<double>::denorm_min()));
    // The extreme differences of two coordinates in range stay in [2^-250, 2^250].
    const double smallest = 0x1p-197, largest = 0x1p249;
    CHECK(std::nextafter(smallest, 1.0) - smallest >= 0x1p-250);
    CHECK(largest - (-largest) <= 0x1p250);
    CHECK(smallest - 0.0 >= 0x1p-250);
}
