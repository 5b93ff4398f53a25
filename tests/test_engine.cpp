// The global path: degenerate inputs, ties, duplicates, scale, nesting, and ground truth.
#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "peel/delaunay.hpp"
#include "peel/generate/scenes.hpp"
#include "peel/reconstruct.hpp"
#include "test_support.hpp"

using namespace peel;
using peel::testing::verify_reconstruction;

namespace {

// Reconstructs on the global path and on the tiled path at several tile
// sizes and thread counts; checks all invariants and that every path agrees.
Reconstruction checked(const std::vector<Point>& points) {
    Options global;
    global.path = Options::Path::global;
    Reconstruction r = reconstruct(points, global);
    verify_reconstruction(points, r);
    for (auto [tile_points, threads] : {std::pair<std::size_t, unsigned>{300, 1}, {2000, 2}, {8192, 0}}) {
        Options tiled;
        tiled.tile_points = tile_points;
        tiled.threads = threads;
        const Reconstruction t = reconstruct(points, tiled);
        INFO("tiled path, " << tile_points << " points a tile, " << threads << " threads");
        verify_reconstruction(points, t);
        REQUIRE(testing::same_result(r, t));
    }
    return r;
}

// Points on a circle, in angular order.
std::vector<Point> circle(std::size_t n, double radius, Point centre = {0, 0}) {
    std::vector<Point> pts;
    for (std::size_t i = 0; i < n; ++i) {
        const double t = 2 * M_PI * static_cast<double>(i) / static_cast<double>(n);
        pts.push_back({centre.x + radius * std::cos(t), centre.y + radius * std::sin(t)});
    }
    return pts;
}

// The edges of a polygon through ids first..first+n-1 in order.
std::vector<Edge> ring_edges(PointId first, std::size_t n) {
    std::vector<Edge> edges;
    for (PointId i = 0; i < n; ++i) edges.push_back(make_edge(first + i, first + static_cast<PointId>((i + 1) % n)));
    std::sort(edges.begin(), edges.end());
    return edges;
}

// All points scaled by s (exact when s is a power of two).
std::vector<Point> scaled(std::vector<Point> pts, double s, Point offset = {0, 0}) {
    for (Point& p : pts) p = {p.x * s + offset.x, p.y * s + offset.y};
    return pts;
}

}  // namespace

TEST_CASE("empty, single and two-point inputs", "[engine][degenerate]") {
    CHECK(checked({}).edges.empty());
    const auto one = checked({{1, 2}});
    CHECK(one.edges.empty());
    CHECK(one.isolated == std::vector<PointId>{0});
    const auto two = checked({{0, 0}, {3, 4}});
    CHECK(two.edges == std::vector<Edge>{{0, 1}});
    CHECK(two.curves.size() == 1);
    CHECK(two.curves.info[0].kind == CurveKind::open);
    CHECK(two.stats.edges.delaunay == 1);
}

TEST_CASE("all duplicates are one isolated vertex with the smallest id", "[engine][degenerate][duplicates]") {
    const auto r = checked(std::vector<Point>(50, Point{7, -3}));
    CHECK(r.edges.empty());
    CHECK(r.isolated == std::vector<PointId>{0});
    CHECK(r.duplicates.size() == 49);
    CHECK(r.stats.input.vertices == 1);
}

TEST_CASE("collinear points give one path and Step 1 removes nothing", "[engine][degenerate][collinear]") {
    std::vector<Point> line;
    for (int i = 0; i < 200; ++i) line.push_back({static_cast<double>((i * 37) % 200), 0.5 * ((i * 37) % 200)});
    const auto r = checked(line);
    CHECK(r.stats.edges.delaunay == 199);
    CHECK(r.stats.edges.step1 == 199);
    CHECK(r.edges.size() == 199);
    REQUIRE(r.curves.size() == 1);
    CHECK(r.curves.info[0].kind == CurveKind::open);
    CHECK(r.curves.info[0].count == 200);
    CHECK(line[r.curves.vertices(0)[0]].x == 0.0);  // starts at the lex-smaller end
}

TEST_CASE("a triangle keeps its two shorter edges", "[engine][degenerate]") {
    const auto r = checked({{0, 0}, {4, 0}, {0, 3}});
    CHECK(r.edges == std::vector<Edge>{{0, 1}, {0, 2}});
}

TEST_CASE("a square of four cocircular points becomes one closed curve", "[engine][ties]") {
    const auto r = checked({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    CHECK(r.edges == ring_edges(0, 4));
    REQUIRE(r.stats.curves.closed == 1);
    CHECK(r.curves.vertices(0)[0] == 0);  // lex-smallest vertex first
}

TEST_CASE("a sampled circle is recovered as one counter-clockwise closed curve", "[engine]") {
    const auto pts = circle(100, 10.0);
    const auto r = checked(pts);
    CHECK(r.edges == ring_edges(0, 100));
    REQUIRE(r.curves.size() == 1);
    CHECK(r.curves.info[0].depth == 0);
    CHECK(signed_area2(r.curves, 0, pts) > 0);
}

TEST_CASE("nested circles become polygons with holes", "[engine][nesting]") {
    std::vector<Point> pts;
    const double radii[] = {100, 80, 60, 40};
    for (double radius : radii) {
        const auto ring = circle(static_cast<std::size_t>(radius * 1.5), radius);
        pts.insert(pts.end(), ring.begin(), ring.end());
    }
    for (const Point& p : circle(30, 5.0, {0, -70})) pts.push_back(p);  // between rings 80 and 60
    const auto r = checked(pts);
    REQUIRE(r.stats.curves.closed == 5);
    CHECK(r.stats.curves.holes == 2);
    const auto polygons = polygons_of(r.curves);
    CHECK(polygons.size() == 3);
    std::vector<int> depths;
    for (const auto& info : r.curves.info) depths.push_back(info.depth);
    std::sort(depths.begin(), depths.end());
    CHECK(depths == std::vector<int>{0, 1, 2, 2, 3});
}

TEST_CASE("duplicates fold onto the smallest id and change nothing else", "[engine][duplicates]") {
    auto pts = circle(60, 5.0);
    const auto clean = checked(pts);
    for (PointId i = 0; i < 60; i += 7) pts.push_back(pts[i]);
    pts.insert(pts.begin(), pts[10]);  // id 0 now duplicates (what becomes) id 11
    const auto r = checked(pts);
    CHECK(r.duplicates.size() == 10);
    CHECK(r.duplicates.front() == 11);
    CHECK(r.edges.size() == clean.edges.size());
}

TEST_CASE("the integer lattice gives the same edges for every input order", "[engine][ties][lattice]") {
    std::vector<Point> lattice;
    for (int x = 0; x < 60; ++x)
        for (int y = 0; y < 60; ++y) lattice.push_back({static_cast<double>(x), static_cast<double>(y)});
    const auto r = checked(lattice);
    const auto dt = delaunay_edges(lattice);
    for (std::uint64_t seed : {1, 2, 3}) {
        const auto perm = testing::permutation(lattice.size(), seed);
        const auto shuffled = testing::permuted(lattice, perm);
        CHECK(testing::edge_geometry(shuffled, delaunay_edges(shuffled)) == testing::edge_geometry(lattice, dt));
        const auto rs = checked(shuffled);
        CHECK(testing::edge_geometry(shuffled, rs.edges) == testing::edge_geometry(lattice, r.edges));
    }
}

TEST_CASE("power-of-two scaling and integer offsets change nothing", "[engine][scale]") {
    generate::Scene scene = generate::generate_scene({"mixed", 3000, 5, 0.0, 0.1});
    const auto base = checked(scene.points);
    for (double s : {std::ldexp(1.0, 400), std::ldexp(1.0, -400), std::ldexp(1.0, -480)}) {
        const auto r = checked(scaled(scene.points, s));
        CHECK(r.edges == base.edges);
    }
    std::vector<Point> lattice;
    for (int i = 0; i < 900; ++i) lattice.push_back({static_cast<double>(i % 30), static_cast<double>((i * 7) % 31)});
    const auto lat = checked(lattice);
    CHECK(checked(scaled(lattice, 1.0, {1e12, -1e12})).edges == lat.edges);
}

TEST_CASE("huge and tiny coordinates never crash and keep the invariants", "[engine][scale]") {
    generate::Scene scene = generate::generate_scene({"circles", 2000, 9, 0.0, 0.0});
    for (double s : {1e300, 1e-300, 1e-310}) checked(scaled(scene.points, s));
    checked(scaled(scene.points, 1e-300, {1e300, 1e300}));
}

TEST_CASE("densely sampled generated scenes are recovered exactly", "[engine][truth]") {
    for (const char* kind : {"circles", "nested", "arcs", "mixed"}) {
        for (std::uint64_t seed : {1, 2}) {
            const auto scene = generate::generate_scene({kind, 20000, seed, 0.0, 0.0});
            INFO(kind << " seed " << seed);
            const auto r = checked(scene.points);
            CHECK(r.edges == scene.truth);
            CHECK(r.stats.curves.closed == scene.closed_curves);
            CHECK(r.stats.curves.open == scene.open_curves);
        }
    }
}

TEST_CASE("shuffled input gives the same geometry", "[engine][order]") {
    for (const char* kind : {"mixed", "lattice"}) {
        const auto scene = generate::generate_scene({kind, 20000, 3, 0.0, 0.2});
        const auto r = checked(scene.points);
        const auto perm = testing::permutation(scene.points.size(), 11);
        const auto shuffled = testing::permuted(scene.points, perm);
        const auto rs = checked(shuffled);
        INFO(kind);
        CHECK(testing::edge_geometry(shuffled, rs.edges) == testing::edge_geometry(scene.points, r.edges));
        CHECK(rs.stats.curves.closed == r.stats.curves.closed);
        CHECK(rs.stats.curves.holes == r.stats.curves.holes);
    }
}

TEST_CASE("the error family carries its data", "[engine][errors]") {
    CHECK_NOTHROW(check_point_count(kMaxPoints));
    try {
        check_point_count(kMaxPoints + 1);
        FAIL("no TooManyPoints");
    } catch (const TooManyPoints& e) {
        CHECK(e.count() == kMaxPoints + 1);
        CHECK(e.limit() == kMaxPoints);
        CHECK(std::string(e.what()).starts_with("too many points for 32-bit ids"));
    }
    const std::vector<Point> points = circle(40, 10.0);
    Options bad;
    bad.jump_ratio = 0.5;
    try {
        reconstruct(points, bad);
        FAIL("no InvalidOption");
    } catch (const InvalidOption& e) {
        CHECK(e.name() == "jump_ratio");
        CHECK(e.value() == std::to_string(0.5));
    }
    Options off;
    CHECK_THROWS_AS(simplify(points, off), InvalidOption);
    const FileError file("pts.xy", 3, "expected a number");
    CHECK(std::string(file.what()) == "pts.xy:3: expected a number");
    CHECK(file.file() == "pts.xy");
    CHECK(file.line() == 3);
    const Error& base = file;  // one family: a caller catches peel::Error
    CHECK(std::string(base.what()) == file.what());
}

TEST_CASE("the path: --tiles N maps onto Options::path and tile_count", "[engine][tiled]") {
    Options o;
    CHECK(o.path == Options::Path::automatic);
    set_tiles(o, 1);
    CHECK(o.path == Options::Path::global);
    CHECK(o.tile_count == 0);
    set_tiles(o, 6);
    CHECK(o.path == Options::Path::tiled);
    CHECK(o.tile_count == 6);
    set_tiles(o, 0);
    CHECK(o.path == Options::Path::automatic);
    CHECK(o.tile_count == 0);
    // About N tiles: the stats count them; the edges are the global path's.
    const auto s = generate::generate_scene({"mixed", 6000, 3, 0.0, 0.0});
    Options global;
    global.path = Options::Path::global;
    const Reconstruction g = reconstruct(s.points, global);
    CHECK(g.stats.tiling.tiles == 0);
    Options tiled;
    tiled.path = Options::Path::tiled;
    tiled.tile_count = 6;
    const Reconstruction t = reconstruct(s.points, tiled);
    CHECK(t.stats.tiling.tiles >= 2);
    CHECK(testing::same_result(g, t));
}
