// Quality metrics on hand-made cases with known answers, and the edge reader.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "../tools/evaluate/segment_grid.hpp"
#include "peel/evaluate/metrics.hpp"
#include "peel/io/edge_reader.hpp"
#include "peel/io/error.hpp"

using namespace peel;
using peel::evaluate::score;
using peel::evaluate::Evaluation;

namespace {

// Edges of a closed polygon through ids first .. first+n-1.
std::vector<Edge> ring(PointId first, PointId n) {
    std::vector<Edge> out;
    for (PointId i = 0; i < n; ++i) out.push_back(make_edge(first + i, first + (i + 1) % n));
    return out;
}

// Edges of an open path through ids first .. first+n-1.
std::vector<Edge> path(PointId first, PointId n) {
    std::vector<Edge> out;
    for (PointId i = 0; i + 1 < n; ++i) out.push_back(make_edge(first + i, first + i + 1));
    return out;
}

// The corners of an axis-aligned square, counter-clockwise from (x, y).
void add_square(std::vector<Point>& pts, double x, double y, double side) {
    pts.insert(pts.end(), {{x, y}, {x + side, y}, {x + side, y + side}, {x, y + side}});
}

// Concatenates edge lists.
std::vector<Edge> operator+(std::vector<Edge> a, const std::vector<Edge>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

}  // namespace

TEST_CASE("a perfect reconstruction scores 1, 1 and distance 0", "[evaluate]") {
    std::vector<Point> pts;
    add_square(pts, 0, 0, 1);
    const auto sq = ring(0, 4);
    const Evaluation e = score(pts, sq, sq);
    CHECK(e.edges.matched == 4);
    CHECK(e.edges.precision == 1.0);
    CHECK(e.edges.recall == 1.0);
    CHECK(e.edges.f1 == 1.0);
    CHECK(e.distance.hausdorff == 0.0);
    CHECK(e.distance.rms == 0.0);
    CHECK(e.distance.median_truth_edge == 1.0);
    CHECK(e.distance.spacing == 0.25);
    CHECK(e.result.closed == 1);
    CHECK(e.result.open == 0);
}

TEST_CASE("a missing edge lowers recall and opens the curve", "[evaluate]") {
    std::vector<Point> pts;
    add_square(pts, 0, 0, 1);
    const auto sq = ring(0, 4);
    const std::vector<Edge> three(sq.begin() + 1, sq.end());  // (0,0)-(1,0) missing
    const Evaluation e = score(pts, sq, three);
    CHECK(e.edges.precision == 1.0);
    CHECK(e.edges.recall == 0.75);
    CHECK(e.edges.f1 == Approx(2 * 0.75 / 1.75));
    CHECK(e.distance.result_to_truth.max == 0.0);
    CHECK(e.distance.truth_to_result.max == 0.5);  // the middle of the missing edge
    CHECK(e.distance.hausdorff == 0.5);
    CHECK(e.result.closed == 0);
    CHECK(e.result.open == 1);
    CHECK(e.truth.closed == 1);
}

TEST_CASE("an extra edge lowers precision and makes junctions", "[evaluate]") {
    std::vector<Point> pts;
    add_square(pts, 0, 0, 1);
    const auto sq = ring(0, 4);
    const Evaluation e = score(pts, sq, sq + std::vector<Edge>{make_edge(0, 2)});
    CHECK(e.edges.precision == 0.8);
    CHECK(e.edges.recall == 1.0);
    CHECK(e.distance.truth_to_result.max == 0.0);
    CHECK(e.distance.result_to_truth.max == 0.5);  // the middle of the diagonal
    CHECK(e.result.junctions == 2);
    CHECK(e.result.closed == 0);
    CHECK(e.result.open == 3);  // split at the two junctions: 0-1-2, 0-3-2, 0-2
    CHECK(e.result.components == 1);
}

TEST_CASE("a shifted curve has Hausdorff and RMS distance equal to the shift", "[evaluate]") {
    const std::vector<Point> pts{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {0, 0.25}, {1, 0.25}, {2, 0.25}, {3, 0.25}};
    const Evaluation e = score(pts, path(0, 4), path(4, 4));
    CHECK(e.edges.matched == 0);
    CHECK(e.edges.precision == 0.0);
    CHECK(e.edges.recall == 0.0);
    CHECK(e.edges.f1 == 0.0);
    CHECK(e.distance.hausdorff == 0.25);
    CHECK(e.distance.rms == Approx(0.25).epsilon(1e-12));
    CHECK(e.distance.result_to_truth.rms == Approx(0.25).epsilon(1e-12));
    CHECK(e.distance.truth_to_result.rms == Approx(0.25).epsilon(1e-12));
    CHECK(e.distance.result_to_truth.samples == 3 * 5);  // 4 pieces of 0.25 per edge, 5 samples
}

TEST_CASE("RMS weighs distance by arc length", "[evaluate]") {
    // Truth: one edge along y = 0; result: the same x range at y = 1 for half and y = 0 for half.
    const std::vector<Point> pts{{0, 0}, {2, 0}, {0, 1}, {1, 1}, {1, 0}};
    const std::vector<Edge> truth{make_edge(0, 1)};
    const std::vector<Edge> result{make_edge(2, 3), make_edge(4, 1)};
    const auto d = evaluate::score_distance(pts, evaluate::normalized_edges(truth, evaluate::canonical_ids(pts)),
                                            evaluate::normalized_edges(result, evaluate::canonical_ids(pts)), 0.125);
    CHECK(d.result_to_truth.max == 1.0);
    CHECK(d.result_to_truth.rms == Approx(std::sqrt(0.5)));  // distance 1 over half the length, 0 over the rest
}

TEST_CASE("topology counts closed and open curves, holes, junctions and crossings", "[evaluate]") {
    std::vector<Point> pts;
    add_square(pts, 0, 0, 10);  // 0-3 outer
    add_square(pts, 2, 2, 6);   // 4-7 hole
    add_square(pts, 4, 4, 2);   // 8-11 island in the hole
    pts.insert(pts.end(), {{20, 0}, {21, 1}, {22, 0}});      // 12-14 open path
    pts.insert(pts.end(), {{30, 0}, {32, 2}, {30, 2}, {32, 0}});  // 15-18 an X of two edges
    const auto edges = ring(0, 4) + ring(4, 4) + ring(8, 4) + path(12, 3) +
                       std::vector<Edge>{make_edge(15, 16), make_edge(17, 18)};
    const auto t = evaluate::topology(pts, evaluate::normalized_edges(edges, evaluate::canonical_ids(pts)));
    CHECK(t.components == 6);
    CHECK(t.closed == 3);
    CHECK(t.open == 3);
    CHECK(t.holes == 1);
    CHECK(t.junctions == 0);
    CHECK(t.crossings == 1);
}

TEST_CASE("a figure-eight through a junction is two closed loops", "[evaluate]") {
    const std::vector<Point> pts{{0, 0}, {1, 1}, {2, 0}, {1, -1}, {-1, 1}, {-2, 0}, {-1, -1}};
    const std::vector<Edge> edges{make_edge(0, 1), make_edge(1, 2), make_edge(2, 3), make_edge(3, 0),
                                  make_edge(0, 4), make_edge(4, 5), make_edge(5, 6), make_edge(6, 0)};
    const auto t = evaluate::topology(pts, evaluate::normalized_edges(edges, evaluate::canonical_ids(pts)));
    CHECK(t.junctions == 1);
    CHECK(t.closed == 2);
    CHECK(t.open == 0);
    CHECK(t.holes == 0);
    CHECK(t.crossings == 0);
}

TEST_CASE("repeated edges count once and equal points are one vertex", "[evaluate]") {
    std::vector<Point> pts;
    add_square(pts, 0, 0, 1);
    pts.push_back({1, 0});  // id 4 duplicates id 1
    const auto sq = ring(0, 4);
    const std::vector<Edge> result{make_edge(0, 4), make_edge(1, 0), make_edge(4, 2), make_edge(2, 3),
                                   make_edge(3, 0), make_edge(3, 0), make_edge(1, 4)};
    const Evaluation e = score(pts, sq, result);
    CHECK(e.edges.result == 4);  // (0,1) three times, (1,2), (2,3), (0,3) twice; (1,4) is a self-loop
    CHECK(e.edges.matched == 4);
    CHECK(e.edges.precision == 1.0);
    CHECK(e.distance.hausdorff == 0.0);
}

TEST_CASE("an empty result has recall 0 and infinite distance", "[evaluate]") {
    std::vector<Point> pts;
    add_square(pts, 0, 0, 1);
    const Evaluation e = score(pts, ring(0, 4), {});
    CHECK(e.edges.precision == 1.0);
    CHECK(e.edges.recall == 0.0);
    CHECK(e.edges.f1 == 0.0);
    CHECK(std::isinf(e.distance.hausdorff));
    CHECK(std::isinf(e.distance.rms));
    CHECK(e.result.components == 0);
}

TEST_CASE("the segment tree finds the nearest segment and the grid every crossing", "[evaluate]") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 100.0), len(-3.0, 3.0);
    std::vector<evaluate::detail::Segment> segs;
    for (PointId i = 0; i < 400; ++i) {
        const Point p{u(rng), u(rng)};
        segs.push_back({p, {p.x + len(rng), p.y + len(rng)}, 2 * i, 2 * i + 1});
    }
    segs.push_back({{0, 0}, {100, 100}, 1000, 1001});  // one long segment across every cell
    const evaluate::detail::SegmentGrid grid(segs, 1.0);
    const evaluate::detail::SegmentTree tree(segs);
    CHECK(std::isinf(evaluate::detail::SegmentTree({}).nearest_distance({0, 0})));
    for (int k = 0; k < 300; ++k) {
        const Point x{u(rng) * 1.4 - 20.0, u(rng) * 1.4 - 20.0};
        double brute = INFINITY;
        for (const auto& s : segs) brute = std::min(brute, evaluate::detail::point_segment_distance(x, s));
        REQUIRE(tree.nearest_distance(x) == brute);
        REQUIRE(tree.nearest(x, static_cast<PointId>(k)).first == brute);  // a hint never changes the answer
    }
    std::size_t brute_crossings = 0;
    for (std::size_t i = 0; i < segs.size(); ++i)
        for (std::size_t j = i + 1; j < segs.size(); ++j) brute_crossings += evaluate::detail::properly_cross(segs[i], segs[j]);
    std::size_t grid_crossings = 0;
    for (const auto& [i, j] : grid.candidate_pairs()) grid_crossings += evaluate::detail::properly_cross(segs[i], segs[j]);
    CHECK(brute_crossings > 10);
    CHECK(grid_crossings == brute_crossings);
}

TEST_CASE("the edge reader accepts what peel writes and reports bad lines", "[evaluate][reader]") {
    using io::parse_edge_list;
    CHECK(parse_edge_list("0 1\n2 1\n", "e", 3) == std::vector<Edge>{{0, 1}, {1, 2}});
    CHECK(parse_edge_list("# truth\r\n0,1\r\n\r\n1;2 # last\r2\t0", "e", 3) ==
          std::vector<Edge>{{0, 1}, {1, 2}, {0, 2}});
    CHECK(parse_edge_list("", "e", 0).empty());
    const auto message = [](std::string_view data) {
        try {
            parse_edge_list(data, "t.edges", 5);
        } catch (const io::IoError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK(message("0 1\n1 5\n") == "t.edges:2: point id 5 out of range (the point file has 5 points)");
    CHECK(message("0 1\n\n1 x\n") == "t.edges:3: expected a point id (a non-negative integer), got \"x\"");
    CHECK(message("0 -1\n") == "t.edges:1: expected a point id (a non-negative integer), got \"-1\"");
    CHECK(message("0 1 2\n") == "t.edges:1: expected two point ids \"i j\", got 3 fields");
    CHECK(message("3 3\n") == "t.edges:1: edge from point 3 to itself");
    CHECK(message("0 99999999999999999999999\n").find("out of range") != std::string::npos);
    CHECK_THROWS_AS(io::read_edge_list("/nonexistent/x.edges", 5), io::IoError);
}

TEST_CASE("holes are counted by depth among many closed curves", "[evaluate]") {
    std::vector<Point> pts;
    std::vector<Edge> edges;
    const auto square = [&](double x, double y, double side) {
        const auto first = static_cast<PointId>(pts.size());
        add_square(pts, x, y, side);
        edges = edges + ring(first, 4);
    };
    square(-1, -1, 102);  // around everything
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j) {
            square(10.0 * i + 1, 10.0 * j + 1, 8);  // holes of the big square
            square(10.0 * i + 3, 10.0 * j + 3, 4);  // islands in each hole: depth 2
        }
    square(200, 200, 5);  // a separate outer boundary
    const auto t = evaluate::topology(pts, evaluate::normalized_edges(edges, evaluate::canonical_ids(pts)));
    CHECK(t.closed == 202);
    CHECK(t.holes == 100);
    CHECK(t.components == 202);
}

TEST_CASE("with clean positions, the truth is measured there and edges still match by id", "[evaluate][noise]") {
    // A square sampled at 40 points, then each point pushed 0.05 outwards or inwards.
    std::vector<Point> clean, noisy;
    std::vector<Edge> truth;
    for (int side = 0; side < 4; ++side)
        for (int k = 0; k < 10; ++k) {
            const double t = k / 10.0;
            const Point p = side == 0 ? Point{t, 0} : side == 1 ? Point{1, t} : side == 2 ? Point{1 - t, 1} : Point{0, 1 - t};
            clean.push_back(p);
        }
    for (std::size_t i = 0; i < clean.size(); ++i) {
        const double push = (i % 2 ? 0.05 : -0.05);
        const Point c = clean[i];
        const bool on_x = c.y == 0 || c.y == 1;
        noisy.push_back(on_x ? Point{c.x, c.y + (c.y == 0 ? -push : push)} : Point{c.x + (c.x == 1 ? push : -push), c.y});
        truth.push_back(Edge{PointId(i), PointId((i + 1) % clean.size())});
    }
    const Evaluation same = peel::evaluate::score(clean, clean, truth, clean, truth, truth);
    const Evaluation plain = score(clean, truth, truth);
    CHECK(same.distance.hausdorff == Approx(plain.distance.hausdorff).margin(1e-12));
    CHECK(same.edges.f1 == 1.0);
    const Evaluation moved = peel::evaluate::score(noisy, clean, truth, noisy, truth, truth);
    CHECK(moved.edges.f1 == 1.0);  // the same ids
    CHECK(moved.distance.hausdorff > 0.04);
    CHECK(moved.distance.hausdorff < 0.08);  // about the push, corners aside
    CHECK(moved.truth.closed == 1);
    CHECK(moved.result.closed == 1);
    REQUIRE(moved.rings);
    CHECK(moved.rings->rings == 1);
    CHECK(moved.rings->recovered == 1);
    CHECK(moved.rings->fragments == 0);
    CHECK(moved.rings->band == Approx(0.05));
    // Two rings over the one: neither follows alone; an open piece is a fragment.
    std::vector<Edge> doubled = truth, open(truth.begin(), truth.end() - 1);
    std::vector<Point> twice = noisy;
    for (const Point& p : noisy) twice.push_back({p.x + 0.01, p.y});
    for (const Edge& e : truth) doubled.push_back(Edge{e.a + 40, e.b + 40});
    const Evaluation two = peel::evaluate::score(noisy, clean, truth, twice, doubled, std::nullopt);
    CHECK(two.rings->recovered == 0);
    CHECK_FALSE(two.edges_scored);
    CHECK(peel::evaluate::score(noisy, clean, truth, noisy, open, open).rings->fragments == 1);
    CHECK_THROWS_AS(peel::evaluate::score(noisy, std::vector<Point>(3), truth, noisy, truth, truth),
                    peel::InvalidOption);
}
