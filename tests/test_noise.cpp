// The μ (noise) and ϑ (self-intersection) stages: their rules checked by brute
// force, tiled == global, and what they restore on generated scenes.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include <catch2/catch.hpp>

#include "engine/noise/centres.hpp"
#include "engine/noise/refine.hpp"
#include "engine/noise/point_index.hpp"
#include "peel/delaunay.hpp"
#include "engine/geometry/edge_order.hpp"
#include "peel/generate/scenes.hpp"
#include "peel/io/text_reader.hpp"
#include "peel/reconstruct.hpp"
#include "test_support.hpp"

using namespace peel;
using namespace peel::detail;  // the engine internals under test
using testing::same_result;
using testing::verify_reconstruction;

namespace {

using Mode = StageParameter::Mode;
constexpr PointId kNoVertex = ~PointId{0};

// A generated scene's points.
generate::Scene scene(const std::string& kind, std::size_t n, double noise, double outliers, std::uint64_t seed = 1) {
    return generate::generate_scene({kind, n, seed, noise, outliers});
}

// Options with μ and ϑ set.
Options with(StageParameter mu, StageParameter theta, unsigned tiles = 1, std::size_t tile_points = 8192,
             unsigned threads = 0) {
    Options o;
    o.mu = mu;
    o.theta = theta;
    set_tiles(o, tiles);
    o.tile_points = tile_points;
    o.threads = threads;
    return o;
}

// Delaunay neighbours of every vertex (brute force from the public edge list).
std::vector<std::vector<PointId>> delaunay_neighbours(std::span<const Point> points) {
    std::vector<std::vector<PointId>> adjacent(points.size());
    for (const Edge& e : delaunay_edges(points)) {
        adjacent[e.a].push_back(e.b);
        adjacent[e.b].push_back(e.a);
    }
    return adjacent;
}

// The flower test of docs/design.md §7 on one vertex, by brute force.
bool is_flower(std::span<const Point> points, PointId v, const std::vector<PointId>& adjacent) {
    if (adjacent.empty()) return false;
    double lo = INFINITY, hi = 0;
    for (PointId q : adjacent) {
        lo = std::min(lo, squared_length(points[v], points[q]));
        hi = std::max(hi, squared_length(points[v], points[q]));
    }
    return hi < 4.0 * lo;
}

// The greedy μ selection written out plainly: sort by priority, select unless
// a selected one lies within μ (quadratic; small inputs only).
std::vector<PointId> brute_centres(std::span<const Point> points, std::vector<PointId> candidates, double mu) {
    std::sort(candidates.begin(), candidates.end(),
              [&](PointId a, PointId b) { return higher_priority(points[a], points[b]); });
    std::vector<PointId> selected;
    for (PointId c : candidates) {
        const bool blocked = std::any_of(selected.begin(), selected.end(), [&](PointId s) {
            return squared_length(points[s], points[c]) <= mu * mu;
        });
        if (!blocked) selected.push_back(c);
    }
    std::sort(selected.begin(), selected.end());
    return selected;
}

// ϑ by brute force: Step-2 edges plus, for every degree-1 vertex, its shortest
// other Delaunay edge when shorter than θ times its one edge.
std::vector<Edge> brute_theta(std::span<const Point> points, const std::vector<Edge>& step2, double theta) {
    const auto adjacent = delaunay_neighbours(points);
    std::vector<std::vector<PointId>> final_adjacent(points.size());
    for (const Edge& e : step2) {
        final_adjacent[e.a].push_back(e.b);
        final_adjacent[e.b].push_back(e.a);
    }
    std::set<Edge> out(step2.begin(), step2.end());
    for (PointId p = 0; p < points.size(); ++p) {
        if (final_adjacent[p].size() != 1) continue;
        const PointId q = final_adjacent[p][0];
        PointId best = kNoVertex;
        for (PointId k : adjacent[p])
            if (k != q && (best == kNoVertex || shorter(points[p], points[k], points[p], points[best]))) best = k;
        if (best != kNoVertex &&
            squared_length(points[p], points[best]) < theta * theta * squared_length(points[p], points[q]))
            out.insert(make_edge(p, best));
    }
    return {out.begin(), out.end()};
}

// For every true curve (a component of the truth), true when the output
// restricted to its points is connected and has no vertex of degree 1.
std::size_t curves_closed_up(const generate::Scene& s, const std::vector<Edge>& output, std::size_t& curves) {
    const std::size_t n = s.points.size();
    std::vector<PointId> parent(n);
    for (PointId i = 0; i < n; ++i) parent[i] = i;
    const auto find = [&](PointId v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    for (const Edge& e : s.truth) parent[find(e.a)] = find(e.b);
    std::map<PointId, std::vector<Edge>> by_curve;
    for (const Edge& e : output)
        if (find(e.a) == find(e.b)) by_curve[find(e.a)].push_back(e);
    std::set<PointId> roots;
    for (const Edge& e : s.truth) roots.insert(find(e.a));
    curves = roots.size();
    std::size_t good = 0;
    for (PointId root : roots) {
        std::map<PointId, int> degree;
        std::map<PointId, PointId> up;
        const auto f2 = [&](PointId v) {
            while (up.count(v) && up[v] != v) v = up[v];
            return v;
        };
        for (const Edge& e : by_curve[root]) {
            ++degree[e.a];
            ++degree[e.b];
            up.emplace(e.a, e.a);
            up.emplace(e.b, e.b);
        }
        for (const Edge& e : by_curve[root]) up[f2(e.a)] = f2(e.b);
        std::set<PointId> components;
        for (auto [v, d] : degree) components.insert(f2(v));
        const bool no_ends = std::none_of(degree.begin(), degree.end(), [](auto& vd) { return vd.second == 1; });
        good += components.size() == 1 && no_ends;
    }
    return good;
}

}  // namespace

TEST_CASE("mu: the centres follow the greedy rule and the retained set rule", "[noise]") {
    const bool keep_uncovered = GENERATE(false, true);
    INFO("keep_uncovered " << keep_uncovered);
    for (double noise : {1.0, 3.0}) {
        const auto s = scene("circles", 2500, noise, 0.1, 7);
        const auto adjacent = delaunay_neighbours(s.points);
        std::vector<PointId> flowers;
        for (PointId v = 0; v < s.points.size(); ++v)
            if (is_flower(s.points, v, adjacent[v])) flowers.push_back(v);
        REQUIRE(!flowers.empty());
        for (double mu : {0.5, 2.0, 6.0}) {
            Options options = with({Mode::value, mu}, {});
            options.keep_uncovered = keep_uncovered;
            const Simplification r = simplify(s.points, options);
            CHECK(r.stats.noise.flower_vertices == flowers.size());
            // The centres are exactly the plain greedy selection over the flower vertices.
            REQUIRE(r.centres == brute_centres(s.points, flowers, mu));
            for (std::size_t i = 0; i < r.centres.size(); ++i)
                for (std::size_t j = i + 1; j < r.centres.size(); ++j)
                    REQUIRE(squared_length(s.points[r.centres[i]], s.points[r.centres[j]]) > mu * mu);
            const auto near_a_centre = [&](PointId p) {
                return std::any_of(r.centres.begin(), r.centres.end(),
                                   [&](PointId c) { return squared_length(s.points[p], s.points[c]) <= mu * mu; });
            };
            for (PointId f : flowers) REQUIRE(near_a_centre(f));
            // Removed: every other vertex; keeping the uncovered, exactly the non-centres within μ of a centre.
            std::vector<PointId> expected_removed;
            for (PointId p = 0; p < s.points.size(); ++p)
                if (!std::binary_search(r.centres.begin(), r.centres.end(), p) &&
                    !std::binary_search(r.duplicates.begin(), r.duplicates.end(), p) &&
                    (!keep_uncovered || near_a_centre(p)))
                    expected_removed.push_back(p);
            REQUIRE(r.removed == expected_removed);
            CHECK(r.stats.mu.simplified_away == expected_removed.size());
            CHECK(r.stats.mu.uncovered ==
                  (keep_uncovered ? r.stats.input.vertices - r.centres.size() - r.removed.size() : 0));
        }
    }
}

TEST_CASE("mu: the net is the greedy rule over the flowers, then over the other vertices", "[noise]") {
    const auto s = scene("circles", 2500, 1.0, 0.0, 7);
    const auto adjacent = delaunay_neighbours(s.points);
    std::vector<PointId> flowers, others;
    for (PointId v = 0; v < s.points.size(); ++v)
        (is_flower(s.points, v, adjacent[v]) ? flowers : others).push_back(v);
    REQUIRE(!flowers.empty());
    for (double mu : {0.5, 2.0, 6.0}) {
        INFO("mu " << mu);
        Options options = with({Mode::value, mu}, {});
        const std::vector<PointId> flower_centres = simplify(s.points, options).centres;
        options.net = true;
        const Simplification r = simplify(s.points, options);
        // The flowers' centres first; then each other vertex farther than μ from every centre so far, in greedy order.
        std::vector<PointId> open;
        for (PointId p : others)
            if (std::none_of(flower_centres.begin(), flower_centres.end(),
                             [&](PointId c) { return squared_length(s.points[p], s.points[c]) <= mu * mu; }))
                open.push_back(p);
        std::vector<PointId> expected = brute_centres(s.points, open, mu);
        CHECK(r.stats.mu.net_centres == expected.size());
        expected.insert(expected.end(), flower_centres.begin(), flower_centres.end());
        std::sort(expected.begin(), expected.end());
        REQUIRE(r.centres == expected);
        // A μ-net: every vertex within μ of a centre, the centres more than μ apart.
        for (PointId p = 0; p < s.points.size(); ++p)
            REQUIRE(std::any_of(r.centres.begin(), r.centres.end(),
                                [&](PointId c) { return squared_length(s.points[p], s.points[c]) <= mu * mu; }));
        CHECK(r.removed.size() == s.points.size() - r.centres.size());
    }
}

TEST_CASE("mu: reconstruct runs Steps 1-2 on the retained set only", "[noise]") {
    const auto s = scene("mixed", 3000, 2.0, 0.0, 3);
    const Reconstruction r = reconstruct(s.points, with({Mode::value, 1.5}, {}));
    verify_reconstruction(s.points, r);
    std::vector<Point> retained;
    std::vector<PointId> ids;
    for (PointId p = 0; p < s.points.size(); ++p)
        if (!std::binary_search(r.removed.begin(), r.removed.end(), p)) {
            retained.push_back(s.points[p]);
            ids.push_back(p);
        }
    Reconstruction plain = reconstruct(retained, with({}, {}));
    for (Edge& e : plain.edges) e = Edge{ids[e.a], ids[e.b]};
    REQUIRE(plain.edges == r.edges);
}

TEST_CASE("mu: a multiple of the spacing is that multiple of the median nearest-neighbour distance", "[noise]") {
    const auto s = scene("circles", 2000, 1.0, 0.0, 5);
    const Reconstruction r = reconstruct(s.points, with({Mode::spacing_multiple, 4.0}, {}));
    const auto adjacent = delaunay_neighbours(s.points);
    std::vector<double> nearest;
    for (PointId v = 0; v < s.points.size(); ++v) {
        double best = INFINITY;
        for (PointId q : adjacent[v]) best = std::min(best, squared_length(s.points[v], s.points[q]));
        nearest.push_back(best);
    }
    std::nth_element(nearest.begin(), nearest.begin() + long(nearest.size() / 2), nearest.end());
    REQUIRE(r.stats.noise.median_spacing == std::sqrt(nearest[nearest.size() / 2]));
    REQUIRE(r.stats.mu.distance == 4.0 * r.stats.noise.median_spacing);
}

TEST_CASE("theta: the restored edges match a brute-force implementation", "[crossings]") {
    for (const char* kind : {"figure8", "arcs", "mixed"}) {
        const auto s = scene(kind, 3000, 0.0, 0.2, 11);
        const Reconstruction step2 = reconstruct(s.points, with({}, {}));
        for (double theta : {1.1, 1.5, 2.0, 3.0}) {
            const Reconstruction r = reconstruct(s.points, with({}, {Mode::value, theta}));
            verify_reconstruction(s.points, r);
            REQUIRE(r.edges == brute_theta(s.points, step2.edges, theta));
            CHECK(r.stats.crossings.added_edges == r.edges.size() - step2.edges.size());
        }
    }
}

TEST_CASE("noise verdict: clean curves and sparse outliers read clean, noise bands read noisy", "[noise]") {
    CHECK_FALSE(reconstruct(scene("mixed", 20000, 0.0, 0.0).points).stats.noise.detected);
    CHECK_FALSE(reconstruct(scene("mixed", 20000, 0.0, 0.6).points).stats.noise.detected);
    CHECK_FALSE(reconstruct(scene("arcs", 20000, 0.0, 0.0).points).stats.noise.detected);
    CHECK(reconstruct(scene("circles", 20000, 1.0, 0.0).points).stats.noise.detected);
    CHECK(reconstruct(scene("mixed", 20000, 3.0, 0.3).points).stats.noise.detected);
}

TEST_CASE("mu and theta: tiled == global at every tile size and thread count", "[noise][crossings][tiled]") {
    const std::vector<std::pair<StageParameter, StageParameter>> settings = {
        {{Mode::value, 2.0}, {}},
        {{Mode::spacing_multiple, 6.0}, {Mode::value, 1.6}},
        {{Mode::automatic, 0.0}, {Mode::automatic, 0.0}},
        {{}, {Mode::automatic, 0.0}},
        {{Mode::automatic, 0.0}, {}},
    };
    // The band of half-width 3 makes --mu auto take the centres (the others: the plain output or a fixed μ).
    const std::vector<generate::Scene> scenes = {scene("circles", 6000, 2.0, 0.1, 2), scene("figure8", 6000, 0.0, 0.0, 3),
                                                 scene("circles", 6000, 3.0, 0.0, 6),
                                                 scene("figure8", 6000, 1.5, 0.2, 4), scene("lattice", 4000, 0.0, 0.1, 5)};
    for (const auto& s : scenes) {
        for (const auto& [mu, theta] : settings) {
            const Reconstruction global = reconstruct(s.points, with(mu, theta, 1));
            verify_reconstruction(s.points, global);
            for (std::size_t tile_points : {300, 2000}) {
                for (unsigned threads : {1u, 4u}) {
                    const Reconstruction tiled = reconstruct(s.points, with(mu, theta, 0, tile_points, threads));
                    REQUIRE(same_result(global, tiled));
                }
            }
            const auto perm = testing::permutation(s.points.size(), 9);
            const auto shuffled = testing::permuted(s.points, perm);
            const Reconstruction moved = reconstruct(shuffled, with(mu, theta, 0, 2000));
            REQUIRE(testing::edge_geometry(shuffled, moved.edges) == testing::edge_geometry(s.points, global.edges));
        }
    }
}

TEST_CASE("theta auto: figure-eight crossings are restored", "[crossings]") {
    std::size_t good = 0, curves = 0;
    for (std::uint64_t seed : {1, 2, 3}) {
        const auto s = scene("figure8", 30000, 0.0, 0.0, seed);
        const Reconstruction r = reconstruct(s.points, with({}, {Mode::automatic, 0.0}, 0));
        verify_reconstruction(s.points, r);
        std::size_t n = 0;
        good += curves_closed_up(s, r.edges, n);
        curves += n;
        CHECK(r.stats.crossings.theta > 1.0);
        CHECK(r.stats.crossings.theta <= 3.0);
    }
    // bench/noise.py measures the rate over more seeds; here it must not regress far.
    CHECK(double(good) >= 0.9 * double(curves));
}

// Regression: with the uncovered points kept, --mu auto gave 5-11 of 30 rings and 87-310 fragments on noise bands.
TEST_CASE("mu auto: a noisy band comes back as its closed curves, close to them", "[noise]") {
    for (double noise : {1.0, 2.0, 4.0}) {
        INFO("noise " << noise);
        const auto s = scene("circles", 20000, noise, 0.0, 1);
        const Reconstruction r = reconstruct(s.points, with({Mode::automatic, 0.0}, {}, 0));
        verify_reconstruction(s.points, r);
        REQUIRE(r.stats.noise.detected);
        REQUIRE(r.stats.mu.distance > 0.0);
        CHECK(r.stats.mu.choice.find("x (plain ") != std::string::npos);
        CHECK(r.stats.curves.closed == s.closed_curves);
        CHECK(r.stats.curves.open + r.stats.curves.isolated_points == 0);
        // The simplified set is the centres; every sample lies near one of them: the output follows the band.
        std::vector<Point> used;
        for (const Edge& e : r.edges) {
            used.push_back(s.points[e.a]);
            used.push_back(s.points[e.b]);
        }
        const PointIndex index(used);
        std::size_t far = 0;
        const double reach = 4 * r.stats.mu.distance;
        for (const Point& p : s.points) far += !index.any_within(p, reach * reach);
        CHECK(far <= s.points.size() / 50);
    }
}

// The mean distance from the vertices of curves to the nearest of the clean samples.
double mean_distance_to(const std::vector<Point>& clean, std::span<const Point> vertices) {
    double total = 0.0;
    for (const Point& v : vertices) {
        double best = INFINITY;
        for (const Point& c : clean) best = std::min(best, squared_length(v, c));
        total += std::sqrt(best);
    }
    return total / double(vertices.size());
}

TEST_CASE("mu: the refined curves are the curves, denser and on the middle of the band", "[noise][refine]") {
    const auto s = scene("circles", 8000, 3.0, 0.0, 2);
    const auto clean = scene("circles", 8000, 0.0, 0.0, 2);  // the same samples, not displaced
    const Reconstruction r = reconstruct(s.points, with({Mode::automatic, 0.0}, {}, 0));
    REQUIRE(r.stats.mu.distance > 0.0);
    REQUIRE(!r.refined.empty());
    CHECK(r.stats.mu.refined_vertices == r.refined.points.size());
    REQUIRE(r.refined.curves.size() == r.curves.size());
    std::vector<Point> coarse;
    for (std::size_t c = 0; c < r.curves.size(); ++c) {
        const CurveInfo &was = r.curves.info[c], &now = r.refined.curves.info[c];
        CHECK(now.kind == was.kind);
        CHECK(now.depth == was.depth);
        CHECK(now.parent == was.parent);
        CHECK(now.count >= (was.kind == CurveKind::closed ? was.count : was.count - 1) * kRefineSubdivision +
                               (was.kind == CurveKind::closed ? 0 : 1));
        for (PointId id : r.curves.vertices(c)) coarse.push_back(s.points[id]);
        // No refined vertex lies farther than μ from the coarse curve's vertices... and their edges' reach.
        const auto refined_curve = r.refined.curves.vertices(c);
        CHECK(squared_length(s.points[r.curves.vertices(c)[0]], r.refined.points[refined_curve[0]]) <=
              4 * r.stats.mu.distance * r.stats.mu.distance);
    }
    const double before = mean_distance_to(clean.points, coarse);
    const double after = mean_distance_to(clean.points, r.refined.points);
    INFO("mean distance to the clean samples: coarse " << before << ", refined " << after);
    CHECK(after < 0.7 * before);
    Options off = with({Mode::automatic, 0.0}, {}, 0);
    off.refine = false;
    const Reconstruction coarse_only = reconstruct(s.points, off);
    CHECK(coarse_only.refined.empty());
    CHECK(coarse_only.edges == r.edges);
    CHECK(reconstruct(s.points, with({}, {}, 0)).refined.empty());  // no μ, nothing to refine
}

// Regression: a band the plain run already gets right (F1 1.0) lost curves under --mu auto.
TEST_CASE("mu auto: where the plain output has no fragments it is the output, byte for byte", "[noise]") {
    for (const char* kind : {"circles", "nested", "lattice"}) {
        const auto s = scene(kind, 20000, std::string(kind) == "circles" ? 0.5 : 0.0, 0.0, 1);
        const Reconstruction plain = reconstruct(s.points, with({}, {}, 0));
        const Reconstruction automatic = reconstruct(s.points, with({Mode::automatic, 0.0}, {}, 0));
        CHECK(automatic.stats.mu.distance == 0.0);
        CHECK(automatic.edges == plain.edges);
        CHECK(automatic.curves.ids == plain.curves.ids);
    }
}

// Regression: a filled integer-lattice block (5 % of "generate lattice") read as noise: all its
// vertices are flowers, and --mu auto then wrote other edges than the plain run (F1 0.9989 -> 0.9856).
TEST_CASE("noise verdict: clean scenes, integer lattices included, read clean and --mu auto is plain", "[noise]") {
    for (const auto kind : generate::scene_kinds()) {
        for (std::uint64_t seed : {1, 2}) {
            for (std::size_t n : {3000, 50000}) {
                INFO(kind << " seed " << seed << " n " << n);
                const auto s = scene(std::string(kind), n, 0.0, 0.0, seed);
                const Reconstruction plain = reconstruct(s.points, with({}, {}, 0));
                CHECK_FALSE(plain.stats.noise.detected);
                CHECK(plain.stats.noise.dense_same_side_vertices < plain.stats.noise.dense_vertices / 50);
                const Reconstruction automatic = reconstruct(s.points, with({Mode::automatic, 0.0}, {}, 0));
                CHECK(automatic.stats.mu.distance == 0.0);
                CHECK(automatic.edges == plain.edges);
            }
        }
    }
}

// Regression: 19 of the paper's 47 Reconstruct inputs read as noise (small drawings, where ends and
// corners are a large share) and --mu auto changed 11 of them; its noise figures 20-21 must still read noisy.
TEST_CASE("noise verdict: the paper's Reconstruct inputs read clean, its Noise_Removal inputs noisy", "[noise][public]") {
    const std::filesystem::path root = std::filesystem::path(PEEL_SHARED_DIR) / "benchmark-data/peeling_the_longest";
    if (!std::filesystem::exists(root)) {
        WARN("no benchmark-data beside the project: skipped");
        return;
    }
    std::size_t files = 0;
    for (const char* folder : {"Reconstruct/Input_Files", "Noise_Removal/Input_Files"}) {
        const bool noisy = std::string(folder).starts_with("Noise");
        for (const auto& entry : std::filesystem::directory_iterator(root / folder)) {
            if (entry.path().extension() != ".txt") continue;
            INFO(entry.path().string());
            const std::vector<Point> points = io::read_text_points(entry.path().string());
            const Reconstruction plain = reconstruct(points, with({}, {}, 0));
            CHECK(plain.stats.noise.detected == noisy);
            if (!noisy) CHECK(reconstruct(points, with({Mode::automatic, 0.0}, {}, 0)).edges == plain.edges);
            ++files;
        }
    }
    CHECK(files == 52);
}

// The verdict reads the same on every path: the same-side count is a star fact like the flowers.
TEST_CASE("noise verdict: the same-side count is equal on the global and tiled paths", "[noise][tiled]") {
    for (double noise : {0.0, 1.0, 2.0}) {
        const auto s = scene("mixed", 20000, noise, 0.2, 4);
        const Reconstruction global = reconstruct(s.points, with({}, {}, 0));
        for (unsigned tiles : {1u, 4u, 16u}) {
            INFO("noise " << noise << " tiles " << tiles);
            const Reconstruction tiled = reconstruct(s.points, with({}, {}, tiles, 1024));
            CHECK(tiled.stats.noise.dense_same_side_vertices == global.stats.noise.dense_same_side_vertices);
            CHECK(tiled.stats.noise.detected == global.stats.noise.detected);
        }
        CHECK(global.stats.noise.detected == (noise >= 1.0));
    }
}

// Regression: 3 collinear points reported "noise detected" (every vertex of a path is a flower).
TEST_CASE("noise verdict: collinear points and fewer than 4 points never read as noise", "[noise]") {
    for (std::size_t n : {2, 3, 10, 1000}) {
        std::vector<Point> line;
        for (std::size_t i = 0; i < n; ++i) line.push_back({1.5 * double(i), -0.5 * double(i)});
        line.push_back(line.front());  // a duplicate changes nothing
        for (unsigned tiles : {0u, 1u}) {
            const Reconstruction r = reconstruct(line, with({Mode::automatic, 0.0}, {}, tiles));
            INFO(n << " points, tiles " << tiles);
            CHECK(r.stats.noise.flower_vertices > 0);
            CHECK_FALSE(r.stats.noise.detected);
            CHECK(r.stats.mu.distance == 0.0);
        }
    }
    const std::vector<Point> triangle{{0, 0}, {1, 0}, {0.5, 0.8}};
    CHECK_FALSE(reconstruct(triangle, with({}, {})).stats.noise.detected);
}

TEST_CASE("mu and theta: bad parameters are refused", "[noise]") {
    const auto s = scene("circles", 500, 0.0, 0.0);
    REQUIRE_THROWS_AS(reconstruct(s.points, with({Mode::value, -1.0}, {})), InvalidOption);
    REQUIRE_THROWS_AS(reconstruct(s.points, with({}, {Mode::value, NAN})), InvalidOption);
    REQUIRE_THROWS_AS(reconstruct(s.points, with({}, {Mode::spacing_multiple, 2.0})), InvalidOption);
    REQUIRE_THROWS_AS(simplify(s.points, with({}, {})), InvalidOption);
}

TEST_CASE("mu and theta: degenerate inputs", "[noise][crossings]") {
    for (std::size_t n : {0, 1, 2, 3, 10}) {
        std::vector<Point> line;
        for (std::size_t i = 0; i < n; ++i) line.push_back({double(i), 2.0 * double(i)});
        for (unsigned tiles : {0u, 1u}) {
            const Reconstruction r = reconstruct(line, with({Mode::automatic, 0.0}, {Mode::automatic, 0.0}, tiles));
            verify_reconstruction(line, r);
            const Reconstruction v = reconstruct(line, with({Mode::value, 1.0}, {Mode::value, 2.0}, tiles));
            verify_reconstruction(line, v);
        }
    }
    std::vector<Point> same(50, Point{1.0, 1.0});
    const Reconstruction r = reconstruct(same, with({Mode::value, 1.0}, {Mode::value, 2.0}, 0));
    verify_reconstruction(same, r);
    REQUIRE(r.duplicates.size() == 49);
}

namespace {

// A figure eight (x = 100 sin t, y = 100 sin t cos t), a ring inside its right
// lobe and a ring around it all, each sampled about 0.4 apart.
std::vector<Point> figure_eight_with_rings() {
    std::vector<Point> points;
    const double pi = std::acos(-1.0);
    const auto ring = [&](double cx, double r, std::size_t n) {
        for (std::size_t k = 0; k < n; ++k)
            points.push_back({cx + r * std::cos(2 * pi * double(k) / double(n)), r * std::sin(2 * pi * double(k) / double(n))});
    };
    for (std::size_t k = 0; k < 1500; ++k) {
        const double t = 2 * pi * (double(k) + 0.5) / 1500.0;
        points.push_back({100 * std::sin(t), 100 * std::sin(t) * std::cos(t)});
    }
    ring(60, 10, 160);
    ring(0, 150, 2400);
    return points;
}

}  // namespace

TEST_CASE("theta: a figure eight's lobes are faces, a ring inside a lobe its hole, on every path", "[crossings][faces]") {
    const std::vector<Point> points = figure_eight_with_rings();
    const Reconstruction global = reconstruct(points, with({}, {Mode::automatic, 0.0}, 1));
    verify_reconstruction(points, global);
    // The lobes, and the small square the four samples around the crossing make.
    std::vector<const Face*> lobes;
    for (const Face& f : global.faces) {
        const double area = ring_area2(f.shell, points) / 2;
        if (area > 1000) lobes.push_back(&f);
        else CHECK(area < 1);
    }
    REQUIRE(lobes.size() == 2);
    REQUIRE_FALSE(global.junctions.empty());
    const auto left = [&](const Face* f) { return points[f->shell[0]].x < 0; };
    const Face& right = left(lobes[0]) ? *lobes[1] : *lobes[0];
    CHECK(left(lobes[0]) != left(lobes[1]));
    REQUIRE(right.holes.size() == 1);
    CHECK(right.holes[0].size() == 160);  // the small ring, clockwise (verify_reconstruction)
    CHECK(global.stats.curves.closed == 2);  // the two rings stay polygons of their own
    for (std::size_t tile_points : {300, 2000})
        for (unsigned threads : {1u, 4u})
            REQUIRE(same_result(global, reconstruct(points, with({}, {Mode::automatic, 0.0}, 0, tile_points, threads))));
    const auto perm = testing::permutation(points.size(), 3);
    const auto shuffled = testing::permuted(points, perm);
    const Reconstruction moved = reconstruct(shuffled, with({}, {Mode::automatic, 0.0}, 0, 2000));
    REQUIRE(moved.faces.size() == global.faces.size());
    for (std::size_t k = 0; k < moved.faces.size(); ++k) {
        REQUIRE(moved.faces[k].shell.size() == global.faces[k].shell.size());
        for (std::size_t i = 0; i < moved.faces[k].shell.size(); ++i)
            REQUIRE(shuffled[moved.faces[k].shell[i]] == points[global.faces[k].shell[i]]);
    }
}

// Regression: a band of half-width 1.5 around a ring of radius 50, 4000 points
// (about 19 sample spacings thick): --mu auto stopped at 4x with 34 fragments
// when it required each larger μ to cut the fragments by a quarter.
// Regression: the flowers of a band one spacing thin are sparse, so the centres
// alone left its stretches without flowers out, and --mu auto returned 6 of the
// 18 rings of this scene with 46 fragments (bridges between nested rings); the
// net's centres cover the band.
TEST_CASE("mu auto: a thin band around nested rings comes back as every ring", "[noise][regression]") {
    const auto s = scene("mixed", 10000, 1.0, 0.0, 1);
    const Reconstruction global = reconstruct(s.points, with({Mode::automatic, 0.0}, {}, 1));
    verify_reconstruction(s.points, global);
    INFO(global.stats.mu.choice);
    CHECK(global.stats.mu.net_centres > 0);
    CHECK(global.stats.curves.closed == s.closed_curves);
    CHECK(global.stats.curves.open + global.stats.curves.isolated_points == 0);
    for (unsigned threads : {1u, 2u})
        REQUIRE(same_result(global, reconstruct(s.points, with({Mode::automatic, 0.0}, {}, 0, 700, threads))));
    Options fixed = with({Mode::value, global.stats.mu.distance}, {}, 0, 700);
    fixed.net = true;  // --mu Nx --net repeats auto's choice
    REQUIRE(reconstruct(s.points, fixed).edges == global.edges);
}

TEST_CASE("mu auto: a thick band around a ring comes out as one ring", "[noise][regression]") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> angle(0.0, 2.0 * std::acos(-1.0)), across(-1.5, 1.5);
    std::vector<Point> points;
    for (int k = 0; k < 4000; ++k) {
        const double t = angle(rng), r = 50.0 + across(rng);
        points.push_back({r * std::cos(t), r * std::sin(t)});
    }
    const Reconstruction global = reconstruct(points, with({Mode::automatic, 0.0}, {}, 1));
    verify_reconstruction(points, global);
    CHECK(global.stats.curves.closed == 1);
    CHECK(global.stats.curves.open == 0);
    INFO(global.stats.mu.choice);
    CHECK(global.stats.mu.choice.starts_with("12x"));
    REQUIRE(same_result(global, reconstruct(points, with({Mode::automatic, 0.0}, {}, 0, 500, 2))));
}
