// The spurious-chain filter: what it drops, and the same result on every path.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <tuple>

#include <catch2/catch.hpp>

#include "engine/curves/chains.hpp"
#include "peel/generate/scenes.hpp"
#include "peel/reconstruct.hpp"
#include "test_support.hpp"

using namespace peel;
using namespace peel::detail;  // the engine internals under test

namespace {

// Reconstruction options with the filter on.
Options filtered(unsigned tiles, std::size_t tile_points = 8192, unsigned threads = 0) {
    Options o;
    o.drop_chains = true;
    set_tiles(o, tiles);
    o.tile_points = tile_points;
    o.threads = threads;
    return o;
}

// Fraction of the output edges that are truth edges.
double precision(const std::vector<Edge>& output, const std::vector<Edge>& truth) {
    std::vector<Edge> common;
    std::set_intersection(output.begin(), output.end(), truth.begin(), truth.end(), std::back_inserter(common));
    return output.empty() ? 1.0 : double(common.size()) / double(output.size());
}

// Fraction of the truth edges found.
double recall(const std::vector<Edge>& output, const std::vector<Edge>& truth) {
    return precision(truth, output);
}

}  // namespace

TEST_CASE("chains: clean generated curves lose nothing", "[chains]") {
    for (const char* kind : {"circles", "nested", "arcs", "mixed"}) {
        const auto s = generate::generate_scene({kind, 20000, 2, 0.0, 0.0});
        const Reconstruction r = reconstruct(s.points, filtered(0));
        testing::verify_reconstruction(s.points, r);
        CHECK(r.stats.filtered.dropped_curves == 0);
        CHECK(r.outliers.empty());
        CHECK(r.edges == s.truth);
    }
}

// With the filter, ϑ auto comes after it, among the curves it kept: the crossings are restored.
TEST_CASE("chains: theta auto after the filter restores the crossings of clean figure-eights", "[chains][crossings]") {
    const auto s = generate::generate_scene({"figure8", 20000, 2, 0.0, 0.0});
    Options o = filtered(0);
    o.theta = {StageParameter::Mode::automatic, 0.0};
    const Reconstruction r = reconstruct(s.points, o);
    testing::verify_reconstruction(s.points, r);
    CHECK(r.stats.crossings.junctions >= 40);
    CHECK(r.stats.crossings.loose_ends <= 2);
    CHECK(precision(r.edges, s.truth) >= 0.99);
    CHECK(recall(r.edges, s.truth) >= 0.99);
    Options global = o;
    global.path = Options::Path::global;
    REQUIRE(testing::same_result(r, reconstruct(s.points, global)));
}

// Regression: --theta auto with --drop-chains turned the 54 polygons of `mixed` at 40 % outliers
// into 0 closed curves (ϑ joined outliers' chains to the curves before the filter could drop them),
// and left every point of `nested` at 60 % isolated.
TEST_CASE("chains: theta auto with the filter is no worse than the filter alone", "[chains][crossings]") {
    for (const auto& [kind, seed, outliers] : {std::tuple{"mixed", 3, 0.4}, std::tuple{"nested", 6, 0.6}}) {
        INFO(kind);
        const auto s = generate::generate_scene({kind, 20000, std::uint64_t(seed), 0.0, outliers});
        const Reconstruction alone = reconstruct(s.points, filtered(0));
        Options both = filtered(0);
        both.theta = {StageParameter::Mode::automatic, 0.0};
        const Reconstruction r = reconstruct(s.points, both);
        testing::verify_reconstruction(s.points, r);
        CHECK(r.stats.curves.closed >= alone.stats.curves.closed);
        CHECK(precision(r.edges, s.truth) >= precision(alone.edges, s.truth) - 0.005);
        CHECK(recall(r.edges, s.truth) >= recall(alone.edges, s.truth) - 0.005);
    }
}

// The ids of the vertices on truth curves, sorted.
std::vector<PointId> truth_vertices(const std::vector<Edge>& truth) {
    std::vector<PointId> ids;
    for (const Edge& e : truth) {
        ids.push_back(e.a);
        ids.push_back(e.b);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    return ids;
}

TEST_CASE("chains: outlier chains go, the curves stay, and every path agrees", "[chains][tiled]") {
    for (double outliers : {0.2, 0.6}) {
        const auto s = generate::generate_scene({"mixed", 20000, 3, 0.0, outliers});
        const Reconstruction plain = reconstruct(s.points, Options{});
        const Reconstruction global = reconstruct(s.points, filtered(1));
        testing::verify_reconstruction(s.points, global);
        CHECK(global.stats.filtered.dropped_curves > 0);
        CHECK(precision(global.edges, s.truth) > precision(plain.edges, s.truth) + 0.1);
        CHECK(recall(global.edges, s.truth) >= recall(plain.edges, s.truth));
        for (std::size_t tile_points : {300, 3000})
            for (unsigned threads : {1u, 3u})
                REQUIRE(testing::same_result(global, reconstruct(s.points, filtered(0, tile_points, threads))));
        const auto perm = testing::permutation(s.points.size(), 5);
        const auto shuffled = testing::permuted(s.points, perm);
        const Reconstruction moved = reconstruct(shuffled, filtered(0, 2000));
        REQUIRE(testing::edge_geometry(shuffled, moved.edges) == testing::edge_geometry(s.points, global.edges));
    }
}

TEST_CASE("chains: spurs are outliers off the truth curves, isolated, and the same on every path", "[chains][tiled]") {
    // A curve sample that itself hangs off the curve in a two-vertex tail with an outlier can be taken out
    // too (measured: 1 of 102 outliers over these scenes); it had no truth edge in the output.
    std::size_t outliers = 0, on_truth = 0;
    for (std::uint64_t seed : {1, 2, 3}) {
        const auto s = generate::generate_scene({"mixed", 10000, seed, 0.0, 0.6});
        const Reconstruction global = reconstruct(s.points, filtered(1));
        testing::verify_reconstruction(s.points, global);
        const std::vector<PointId> on_curves = truth_vertices(s.truth);
        std::vector<PointId> wrong;
        std::set_intersection(global.outliers.begin(), global.outliers.end(), on_curves.begin(), on_curves.end(),
                              std::back_inserter(wrong));
        on_truth += wrong.size();
        outliers += global.outliers.size();
        REQUIRE(testing::same_result(global, reconstruct(s.points, filtered(0, 500, 2))));
    }
    CHECK(outliers > 0);
    CHECK(on_truth * 20 <= outliers);
}

// kSamples points on a circle of radius 10 and its edges (sorted).
constexpr int kSamples = 40;
std::pair<std::vector<Point>, std::vector<Edge>> circle_of_samples() {
    std::vector<Point> points;
    std::vector<Edge> circle;
    for (int i = 0; i < kSamples; ++i) {
        const double a = 2.0 * 3.14159265358979323846 * i / kSamples;
        points.push_back({10.0 * std::cos(a), 10.0 * std::sin(a)});
        circle.push_back(make_edge(PointId(i), PointId((i + 1) % kSamples)));
    }
    std::sort(circle.begin(), circle.end());
    return {points, circle};
}

// The edges of Steps 1-2 on the global path without the filter.
std::vector<Edge> unfiltered_edges(const std::vector<Point>& points) {
    Options o = filtered(1);
    o.drop_chains = false;
    return reconstruct(points, o).edges;
}

// The filtered global result, once it is checked: its invariants, the edges it
// keeps, the outliers it takes out, and the same result on the tiled path.
Reconstruction check_filtered(const std::vector<Point>& points, const std::vector<Edge>& edges,
                              const std::vector<PointId>& outliers) {
    const Reconstruction global = reconstruct(points, filtered(1));
    testing::verify_reconstruction(points, global);
    CHECK(global.edges == edges);
    CHECK(global.outliers == outliers);
    CHECK(testing::same_result(global, reconstruct(points, filtered(0, 8, 2))));
    return global;
}

TEST_CASE("chains: an outlier that broke a circle is taken out and the circle closes", "[chains][tiled]") {
    auto [points, circle] = circle_of_samples();
    const double spacing = 2.0 * 10.0 * std::sin(3.14159265358979323846 / kSamples);
    points.push_back({10.0 + 0.9 * spacing, 0.0});  // outside sample 0, nearer to it than its neighbours are
    const PointId outlier = kSamples;
    REQUIRE(unfiltered_edges(points) != circle);  // the outlier took one of sample 0's edges
    const Reconstruction global = check_filtered(points, circle, {outlier});
    CHECK(global.isolated == std::vector<PointId>{outlier});
    CHECK(global.stats.outliers.taken_out == 1);
    CHECK(global.stats.outliers.rounds == 1);
    CHECK(global.stats.curves.closed == 1);
}

TEST_CASE("chains: a tail of two outliers that broke a circle is taken out", "[chains][tiled]") {
    auto [points, circle] = circle_of_samples();
    const double spacing = 2.0 * 10.0 * std::sin(3.14159265358979323846 / kSamples);
    points.push_back({10.0 + 0.9 * spacing, 0.0});
    points.push_back({10.0 + 1.7 * spacing, 0.35 * spacing});  // beyond the first outlier
    REQUIRE(unfiltered_edges(points) != circle);
    check_filtered(points, circle, {kSamples, kSamples + 1});
}

TEST_CASE("chains: an outlier between two samples that the circle detoured through is taken out", "[chains][tiled]") {
    auto [points, circle] = circle_of_samples();
    const double spacing = 2.0 * 10.0 * std::sin(3.14159265358979323846 / kSamples);
    const double half = 3.14159265358979323846 / kSamples;  // the direction of the chord 0-1's midpoint
    const double out = 10.0 * std::cos(half) + 0.25 * spacing;
    points.push_back({out * std::cos(half), out * std::sin(half)});  // a quarter spacing outside chord 0-1
    const std::vector<Edge> plain = unfiltered_edges(points);
    REQUIRE(std::binary_search(plain.begin(), plain.end(), make_edge(0, kSamples)));
    REQUIRE(std::binary_search(plain.begin(), plain.end(), make_edge(1, kSamples)));
    CHECK(check_filtered(points, circle, {kSamples}).stats.curves.closed == 1);
}

TEST_CASE("chains: a long tail of outliers far apart that broke a circle is taken out", "[chains][tiled]") {
    auto [points, circle] = circle_of_samples();
    const double spacing = 2.0 * 10.0 * std::sin(3.14159265358979323846 / kSamples);
    points.push_back({10.0 + 0.9 * spacing, 0.0});  // took an edge of sample 0 ...
    points.push_back({10.0 + 4.9 * spacing, 0.3 * spacing});  // ... and links on to outliers four spacings apart
    points.push_back({10.0 + 8.9 * spacing, -0.2 * spacing});
    REQUIRE(unfiltered_edges(points).size() == circle.size() + 2);
    check_filtered(points, circle, {kSamples, kSamples + 1, kSamples + 2});
}

TEST_CASE("chains: outliers linked far apart past the end of an arc are taken out, the arc stays", "[chains][tiled]") {
    constexpr int kArc = 30;  // a quarter circle of radius 10, open, ending at (0, 10)
    std::vector<Point> points;
    std::vector<Edge> arc;
    for (int i = 0; i < kArc; ++i) {
        const double a = 0.5 * 3.14159265358979323846 * i / (kArc - 1);
        points.push_back({10.0 * std::cos(a), 10.0 * std::sin(a)});
        if (i > 0) arc.push_back(make_edge(PointId(i - 1), PointId(i)));
    }
    const double spacing = std::hypot(points[1].x - points[0].x, points[1].y - points[0].y);
    points.push_back({-4.0 * spacing, 10.0 + 0.3 * spacing});  // four spacings past the end ...
    points.push_back({-8.0 * spacing, 10.0 - 0.2 * spacing});  // ... and four more
    REQUIRE(unfiltered_edges(points).size() == arc.size() + 2);
    check_filtered(points, arc, {kArc, kArc + 1});
}

TEST_CASE("chains: tiny and empty inputs with the filter", "[chains]") {
    for (std::size_t n : {0, 1, 2, 3, 9}) {
        std::vector<Point> line;
        for (std::size_t i = 0; i < n; ++i) line.push_back({double(i), 0.0});
        const Reconstruction r = reconstruct(line, filtered(1));
        testing::verify_reconstruction(line, r);
        CHECK(r.outliers.empty());
        CHECK(testing::same_result(r, reconstruct(line, filtered(0))));
    }
}

TEST_CASE("chains: with mu the outliers come from the retained set, the same on every path", "[chains][noise][tiled]") {
    const auto s = generate::generate_scene({"circles", 8000, 4, 1.0, 0.3});
    Options o = filtered(1);
    o.mu = {StageParameter::Mode::automatic, 0.0};
    const Reconstruction global = reconstruct(s.points, o);
    testing::verify_reconstruction(s.points, global);
    std::vector<PointId> both;
    std::set_intersection(global.outliers.begin(), global.outliers.end(), global.removed.begin(), global.removed.end(),
                          std::back_inserter(both));
    CHECK(both.empty());
    o.path = Options::Path::automatic;
    o.tile_points = 400;
    o.threads = 2;
    REQUIRE(testing::same_result(global, reconstruct(s.points, o)));
}

// Two arcs of kArcSamples samples 2 degrees apart on one circle with a gap of
// `gap` spacings between their ends (the whole well under half the circle, so
// the chord between the far ends is no edge); the arcs' edges (sorted).
constexpr int kArcSamples = 20;
std::pair<std::vector<Point>, std::vector<Edge>> arcs_with_gap(double gap) {
    const double step = 2.0 * 3.14159265358979323846 / 180.0;
    std::vector<Point> points;
    std::vector<Edge> arcs;
    for (int arc = 0; arc < 2; ++arc)
        for (int i = 0; i < kArcSamples; ++i) {
            const double a = step * (i + arc * (kArcSamples - 1 + gap));
            points.push_back({50.0 * std::cos(a), 50.0 * std::sin(a)});
            if (i > 0) arcs.push_back(make_edge(PointId(arc * kArcSamples + i - 1), PointId(arc * kArcSamples + i)));
        }
    std::sort(arcs.begin(), arcs.end());
    return {points, arcs};
}

// Options with the jump filter at `ratio`.
Options jumps(double ratio, unsigned tiles = 1, std::size_t tile_points = 8192, unsigned threads = 0) {
    Options o;
    o.jump_ratio = ratio;
    set_tiles(o, tiles);
    o.tile_points = tile_points;
    o.threads = threads;
    return o;
}

TEST_CASE("jumps: the edge across a gap between two arcs goes, and every path agrees", "[chains][jumps][tiled]") {
    const auto [points, arcs] = arcs_with_gap(10.0);
    const Edge jump = make_edge(kArcSamples - 1, kArcSamples);
    std::vector<Edge> with_jump = arcs;
    with_jump.insert(std::upper_bound(with_jump.begin(), with_jump.end(), jump), jump);
    REQUIRE(reconstruct(points, Options{}).edges == with_jump);  // Steps 1-2 link the ends across the gap
    const Reconstruction r = reconstruct(points, jumps(6.0));
    testing::verify_reconstruction(points, r);
    CHECK(r.edges == arcs);
    CHECK(r.stats.filtered.jump_edges == 1);
    CHECK(r.stats.curves.open == 2);
    CHECK(testing::same_result(r, reconstruct(points, jumps(6.0, 0, 8, 2))));
    CHECK(reconstruct(points, jumps(12.0)).edges == with_jump);  // the gap is about 10 spacings
}

TEST_CASE("jumps: clean curves keep every edge, noisy ones agree on every path", "[chains][jumps][tiled]") {
    for (const char* kind : {"circles", "nested", "arcs", "mixed", "lattice"}) {
        const auto s = generate::generate_scene({kind, 20000, 2, 0.0, 0.0});
        const Reconstruction r = reconstruct(s.points, jumps(6.0, 0));
        testing::verify_reconstruction(s.points, r);
        CHECK(r.edges == reconstruct(s.points, Options{}).edges);
        CHECK(r.stats.filtered.jump_edges == 0);
    }
    const auto noisy = generate::generate_scene({"mixed", 20000, 3, 1.5, 0.05});
    const Reconstruction global = reconstruct(noisy.points, jumps(6.0));
    testing::verify_reconstruction(noisy.points, global);
    CHECK(global.stats.filtered.jump_edges > 0);
    for (std::size_t tile_points : {300, 3000})
        for (unsigned threads : {1u, 3u})
            REQUIRE(testing::same_result(global, reconstruct(noisy.points, jumps(6.0, 0, tile_points, threads))));
    const auto perm = testing::permutation(noisy.points.size(), 7);
    const auto shuffled = testing::permuted(noisy.points, perm);
    REQUIRE(testing::edge_geometry(shuffled, reconstruct(shuffled, jumps(6.0, 0, 2000)).edges) ==
            testing::edge_geometry(noisy.points, global.edges));
}

TEST_CASE("jumps: a ratio below 1 or not finite is refused", "[chains][jumps][errors]") {
    const auto [points, arcs] = arcs_with_gap(10.0);
    for (double bad : {0.5, -1.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
        CHECK_THROWS_AS(reconstruct(points, jumps(bad)), InvalidOption);
}

// Options of `peel --auto`: μ and ϑ automatic, the chain filter where outlier chains are detected.
Options automatic_modes(bool filter_when_detected, unsigned tiles = 0, std::size_t tile_points = 8192) {
    Options o;
    o.mu = {StageParameter::Mode::automatic, 0.0};
    o.theta = {StageParameter::Mode::automatic, 0.0};
    o.drop_chains = filter_when_detected;
    o.drop_chains_when_outliers = filter_when_detected;
    set_tiles(o, tiles);
    o.tile_points = tile_points;
    return o;
}

// Regression: --auto dropped every curve of a noise band of half-width 0.5 (its zig-zag reads as a chain).
TEST_CASE("auto chains: no outlier chains on noise bands and clean curves, so the filter stays off", "[chains][noise]") {
    for (const auto& [kind, points, noise] : {std::tuple{"circles", 2000, 0.5}, std::tuple{"circles", 2000, 1.0},
                                              std::tuple{"mixed", 20000, 0.0}, std::tuple{"figure8", 3000, 0.0}}) {
        INFO(kind << " " << points << " noise " << noise);
        const auto s = generate::generate_scene({kind, std::size_t(points), 1, noise, 0.0});
        const Reconstruction with_verdict = reconstruct(s.points, automatic_modes(true));
        testing::verify_reconstruction(s.points, with_verdict);
        CHECK(!with_verdict.stats.outliers.chains);
        CHECK(with_verdict.stats.filtered.dropped_curves == 0);
        const Reconstruction without_filter = reconstruct(s.points, automatic_modes(false));
        CHECK(with_verdict.edges == without_filter.edges);
        CHECK(with_verdict.curves.ids == without_filter.curves.ids);
        CHECK(with_verdict.isolated == without_filter.isolated);
        CHECK(with_verdict.refined.points == without_filter.refined.points);
    }
}

TEST_CASE("auto chains: outlier chains are detected and filtered as --drop-chains does, on every path", "[chains][tiled]") {
    for (double outliers : {0.2, 0.6}) {
        INFO("outliers " << outliers);
        const auto s = generate::generate_scene({"mixed", 20000, 3, 0.0, outliers});
        Options forced = filtered(1);
        Options when_detected = forced;
        when_detected.drop_chains_when_outliers = true;
        const Reconstruction global = reconstruct(s.points, when_detected);
        testing::verify_reconstruction(s.points, global);
        CHECK(global.stats.outliers.chains);
        REQUIRE(testing::same_result(global, reconstruct(s.points, forced)));
        for (std::size_t tile_points : {300, 3000}) {
            set_tiles(when_detected, 0);
            when_detected.tile_points = tile_points;
            REQUIRE(testing::same_result(global, reconstruct(s.points, when_detected)));
        }
    }
}
