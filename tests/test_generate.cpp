// Tests of the synthetic scene generator: determinism, counts, truth structure, validation.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "peel/errors.hpp"
#include "peel/generate/scenes.hpp"

using peel::Edge;
using peel::Point;
using peel::PointId;
using peel::generate::generate_scene;
using peel::generate::Scene;
using peel::generate::scene_kinds;
using peel::generate::SceneSpec;

namespace {

// A spec with the given fields.
SceneSpec spec(const std::string& kind, std::size_t points, std::uint64_t seed = 1, double noise = 0.0,
               double outliers = 0.0) {
    SceneSpec s;
    s.kind = kind;
    s.points = points;
    s.seed = seed;
    s.noise = noise;
    s.outliers = outliers;
    return s;
}

// Every kind name as a string.
std::vector<std::string> all_kinds() {
    std::vector<std::string> out;
    for (const auto k : scene_kinds()) out.emplace_back(k);
    return out;
}

// The number of outliers a spec asks for.
std::size_t outlier_count(const SceneSpec& s) {
    return static_cast<std::size_t>(std::llround(s.outliers * static_cast<double>(s.points)));
}

// Truth degree of every point.
std::vector<int> degrees(const Scene& sc) {
    std::vector<int> deg(sc.points.size(), 0);
    for (const Edge& e : sc.truth) {
        ++deg[e.a];
        ++deg[e.b];
    }
    return deg;
}

// Shape of the truth graph: its non-trivial components split into cycles and paths.
struct Components {
    std::size_t cycles = 0;
    std::size_t paths = 0;
    std::size_t other = 0;  // neither a simple cycle nor a simple path
};

// Union-find root with path halving.
PointId root(std::vector<PointId>& parent, PointId v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
}

// Classifies the truth components by their vertex and edge counts.
Components components(const Scene& sc) {
    const std::size_t n = sc.points.size();
    std::vector<PointId> parent(n);
    for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<PointId>(i);
    for (const Edge& e : sc.truth) parent[root(parent, e.a)] = root(parent, e.b);
    const std::vector<int> deg = degrees(sc);
    std::vector<std::size_t> verts(n, 0), edges(n, 0), ends(n, 0);
    for (std::size_t v = 0; v < n; ++v) {
        if (deg[v] == 0) continue;
        const PointId r = root(parent, static_cast<PointId>(v));
        ++verts[r];
        if (deg[v] == 1) ++ends[r];
    }
    for (const Edge& e : sc.truth) ++edges[root(parent, e.a)];
    Components c;
    for (std::size_t r = 0; r < n; ++r) {
        if (verts[r] == 0) continue;
        if (edges[r] == verts[r] && ends[r] == 0) {
            ++c.cycles;
        } else if (edges[r] + 1 == verts[r] && ends[r] == 2) {
            ++c.paths;
        } else {
            ++c.other;
        }
    }
    return c;
}

// Lexicographic point order for duplicate checks.
bool point_less(const Point& p, const Point& q) { return p.x != q.x ? p.x < q.x : p.y < q.y; }

// Number of points that repeat another point's coordinates.
std::size_t duplicate_count(const Scene& sc) {
    std::vector<Point> sorted = sc.points;
    std::sort(sorted.begin(), sorted.end(), point_less);
    std::size_t dups = 0;
    for (std::size_t i = 1; i < sorted.size(); ++i) dups += sorted[i] == sorted[i - 1];
    return dups;
}

// Length of a truth edge.
double edge_length(const Scene& sc, const Edge& e) {
    return std::hypot(sc.points[e.a].x - sc.points[e.b].x, sc.points[e.a].y - sc.points[e.b].y);
}

// Whether some point other than p and q lies strictly inside the disk with diameter pq.
bool disk_occupied(const Scene& sc, PointId p, PointId q) {
    const Point& a = sc.points[p];
    const Point& b = sc.points[q];
    for (std::size_t i = 0; i < sc.points.size(); ++i) {
        if (i == p || i == q) continue;
        const Point& x = sc.points[i];
        if ((a.x - x.x) * (b.x - x.x) + (a.y - x.y) * (b.y - x.y) < 0.0) return true;
    }
    return false;
}

// Median truth edge length.
double median_edge(const Scene& sc) {
    std::vector<double> len;
    for (const Edge& e : sc.truth) len.push_back(edge_length(sc, e));
    std::nth_element(len.begin(), len.begin() + static_cast<std::ptrdiff_t>(len.size() / 2), len.end());
    return len[len.size() / 2];
}

}  // namespace

TEST_CASE("scene kinds are listed in a stable order", "[generate]") {
    const std::vector<std::string> expected{"circles", "nested", "arcs", "mixed", "lattice", "figure8"};
    CHECK(all_kinds() == expected);
}

TEST_CASE("the same spec gives the same scene", "[generate]") {
    for (const auto& kind : all_kinds()) {
        CAPTURE(kind);
        const SceneSpec s = spec(kind, 6000, 42, 0.3, 0.05);
        const Scene one = generate_scene(s);
        const Scene two = generate_scene(s);
        CHECK(one.points == two.points);
        CHECK(one.truth == two.truth);
        CHECK(one.closed_curves == two.closed_curves);
        CHECK(one.open_curves == two.open_curves);
        CHECK(one.crossings == two.crossings);
    }
}

TEST_CASE("a different seed gives different points", "[generate]") {
    for (const auto& kind : all_kinds()) {
        CAPTURE(kind);
        const Scene one = generate_scene(spec(kind, 3000, 1));
        const Scene two = generate_scene(spec(kind, 3000, 2));
        REQUIRE(one.points.size() == two.points.size());
        CHECK(one.points != two.points);
        CHECK(one.truth != two.truth);
    }
}

TEST_CASE("point ids carry no curve order", "[generate]") {
    for (const auto& kind : all_kinds()) {
        CAPTURE(kind);
        const Scene sc = generate_scene(spec(kind, 20000, 4));
        REQUIRE(sc.truth.size() > 1000);
        const auto neighbours =
            std::count_if(sc.truth.begin(), sc.truth.end(), [](const Edge& e) { return e.b == e.a + 1; });
        CHECK(static_cast<std::size_t>(neighbours) < sc.truth.size() / 100);
    }
}

TEST_CASE("the point count is exact", "[generate]") {
    for (const auto& kind : all_kinds()) {
        for (const std::size_t n : {0u, 1u, 2u, 3u, 5u, 7u, 50u, 101u, 1000u, 12345u}) {
            for (const double f : {0.0, 0.1, 0.5, 0.99}) {
                CAPTURE(kind, n, f);
                const Scene sc = generate_scene(spec(kind, n, 3, 0.0, f));
                CHECK(sc.points.size() == n);
                CHECK(sc.truth.size() <= n);
            }
        }
    }
}

TEST_CASE("truth edges are valid", "[generate]") {
    for (const auto& kind : all_kinds()) {
        for (const std::size_t n : {5u, 60u, 4000u}) {
            CAPTURE(kind, n);
            const Scene sc = generate_scene(spec(kind, n, 5, 0.2, 0.1));
            for (const Edge& e : sc.truth) {
                REQUIRE(e.a < e.b);
                REQUIRE(e.b < sc.points.size());
            }
            CHECK(std::is_sorted(sc.truth.begin(), sc.truth.end()));
            CHECK(std::adjacent_find(sc.truth.begin(), sc.truth.end()) == sc.truth.end());
            const std::vector<int> deg = degrees(sc);
            CHECK(*std::max_element(deg.begin(), deg.end()) <= 2);
        }
    }
}

TEST_CASE("outliers carry no truth edges", "[generate]") {
    for (const auto& kind : {"circles", "nested", "arcs", "mixed", "figure8"}) {
        for (const double f : {0.0, 0.02, 0.3}) {
            CAPTURE(kind, f);
            const SceneSpec s = spec(kind, 4999, 9, 0.0, f);  // 0.3 * 4999 rounds up
            const Scene sc = generate_scene(s);
            const std::vector<int> deg = degrees(sc);
            CHECK(static_cast<std::size_t>(std::count(deg.begin(), deg.end(), 0)) == outlier_count(s));
        }
    }
}

TEST_CASE("closed kinds are made of cycles", "[generate]") {
    for (const auto& kind : {"circles", "nested", "figure8"}) {
        for (const std::size_t n : {500u, 20000u}) {
            CAPTURE(kind, n);
            const Scene sc = generate_scene(spec(kind, n, 11, 0.0, 0.05));
            const std::vector<int> deg = degrees(sc);
            for (const int d : deg) REQUIRE((d == 0 || d == 2));
            const Components c = components(sc);
            CHECK(c.other == 0);
            CHECK(c.paths == 0);
            CHECK(c.cycles == sc.closed_curves);
            CHECK(sc.open_curves == 0);
            CHECK(sc.closed_curves > 0);
        }
    }
}

TEST_CASE("several curves for a moderate scene", "[generate]") {
    CHECK(generate_scene(spec("circles", 10000)).closed_curves >= 4);
    CHECK(generate_scene(spec("arcs", 10000)).open_curves >= 4);
    CHECK(generate_scene(spec("nested", 10000)).closed_curves >= 9);
    CHECK(generate_scene(spec("figure8", 10000)).crossings >= 4);
}

TEST_CASE("figure-eight scenes count their crossings", "[generate]") {
    const Scene sc = generate_scene(spec("figure8", 10000, 2));
    CHECK(sc.crossings == sc.closed_curves);
    CHECK(sc.crossings > 0);
    CHECK(generate_scene(spec("mixed", 10000, 2)).crossings == 0);
}

TEST_CASE("open curves have exactly two ends", "[generate]") {
    for (const auto& kind : {"arcs", "mixed", "lattice"}) {
        for (const std::uint64_t seed : {1u, 2u, 3u}) {
            CAPTURE(kind, seed);
            const Scene sc = generate_scene(spec(kind, 30000, seed));
            const std::vector<int> deg = degrees(sc);
            const Components c = components(sc);
            CHECK(c.other == 0);
            CHECK(c.paths == sc.open_curves);
            CHECK(c.cycles == sc.closed_curves);
            CHECK(static_cast<std::size_t>(std::count(deg.begin(), deg.end(), 1)) == 2 * sc.open_curves);
            CHECK(sc.open_curves > 0);
        }
    }
}

TEST_CASE("the nesting kinds nest", "[generate]") {
    // Every nested group has at least three curves, so there are many more curves than cells.
    const Scene sc = generate_scene(spec("nested", 20000, 4));
    const Scene single = generate_scene(spec("circles", 20000, 4));
    CHECK(sc.closed_curves >= 3 * 9);
    CHECK(single.closed_curves > 0);
}

TEST_CASE("no point repeats another", "[generate]") {
    for (const auto& kind : all_kinds()) {
        for (const double noise : {0.0, 0.4}) {
            CAPTURE(kind, noise);
            CHECK(duplicate_count(generate_scene(spec(kind, 20000, 6, noise, 0.2))) == 0);
        }
    }
}

TEST_CASE("lattice scenes have integer coordinates and a full block", "[generate]") {
    for (const double f : {0.0, 0.1}) {
        CAPTURE(f);
        const SceneSpec s = spec("lattice", 40000, 8, 0.0, f);
        const Scene sc = generate_scene(s);
        for (const Point& p : sc.points) {
            REQUIRE(p.x == std::round(p.x));
            REQUIRE(p.y == std::round(p.y));
        }
        CHECK(duplicate_count(sc) == 0);
        // the block: about 5 % of the points, all on integer points, none on a curve
        const std::vector<int> deg = degrees(sc);
        const auto free_points = static_cast<std::size_t>(std::count(deg.begin(), deg.end(), 0));
        const auto block = static_cast<std::size_t>(std::pow(std::floor(std::sqrt(0.05 * 40000.0)), 2.0));
        CHECK(free_points >= outlier_count(s) + block);
        CHECK(free_points <= outlier_count(s) + block + 40);  // plus samples lost to rounding
        // a block row: some point has both lattice neighbours present
        std::vector<Point> sorted = sc.points;
        std::sort(sorted.begin(), sorted.end(), point_less);
        std::size_t runs = 0;
        for (std::size_t i = 2; i < sorted.size(); ++i)
            runs += sorted[i].x == sorted[i - 2].x && sorted[i].y == sorted[i - 2].y + 2.0;
        CHECK(runs >= block / 2);
        const double spacing = median_edge(sc);
        CHECK(spacing >= 3.0);
        CHECK(spacing <= 6.0);
    }
}

TEST_CASE("the domain grows with the point count", "[generate]") {
    for (const auto& kind : {"circles", "nested", "arcs", "mixed", "figure8"}) {
        for (const std::size_t n : {100u, 10000u, 90000u}) {
            CAPTURE(kind, n);
            const double side = 10.0 * std::sqrt(static_cast<double>(n));
            const Scene sc = generate_scene(spec(kind, n, 1, 0.0, 0.1));
            double lo = std::numeric_limits<double>::infinity(), hi = -lo;
            for (const Point& p : sc.points) {
                lo = std::min({lo, p.x, p.y});
                hi = std::max({hi, p.x, p.y});
            }
            CHECK(lo >= 0.0);
            CHECK(hi <= side);
            CHECK(hi >= 0.8 * side);
        }
    }
}

TEST_CASE("curve samples are evenly spaced", "[generate]") {
    for (const auto& kind : {"circles", "nested", "arcs", "mixed", "figure8"}) {
        CAPTURE(kind);
        const Scene sc = generate_scene(spec(kind, 20000, 12));
        const double median = median_edge(sc);
        for (const Edge& e : sc.truth) {
            const double len = edge_length(sc, e);
            REQUIRE(len > 0.45 * median);
            REQUIRE(len < 1.6 * median);
        }
    }
}

TEST_CASE("consecutive samples are Gabriel neighbours", "[generate]") {
    // No other point in the disk spanned by a truth edge: curves are far apart
    // compared to the sample spacing, so Peel keeps every truth edge.
    for (const auto& kind : {"circles", "nested", "arcs", "mixed"}) {
        CAPTURE(kind);
        const Scene sc = generate_scene(spec(kind, 4000, 13));
        std::size_t crowded = 0;
        for (const Edge& e : sc.truth) crowded += disk_occupied(sc, e.a, e.b);
        CHECK(crowded == 0);
    }
}

TEST_CASE("open curve ends cannot be joined", "[generate]") {
    // Every disk spanned by two curve ends holds a point: Peel leaves them open.
    for (const auto& kind : {"arcs", "mixed"}) {
        for (const std::uint64_t seed : {1u, 2u}) {
            CAPTURE(kind, seed);
            const Scene sc = generate_scene(spec(kind, 20000, seed));
            const std::vector<int> deg = degrees(sc);
            std::vector<PointId> ends;
            for (std::size_t v = 0; v < deg.size(); ++v)
                if (deg[v] == 1) ends.push_back(static_cast<PointId>(v));
            REQUIRE(ends.size() >= 2);
            std::size_t open_pairs = 0;
            for (std::size_t i = 0; i < ends.size(); ++i)
                for (std::size_t j = i + 1; j < ends.size(); ++j)
                    open_pairs += !disk_occupied(sc, ends[i], ends[j]);
            CHECK(open_pairs == 0);
        }
    }
}

TEST_CASE("noise moves only curve samples, by at most the band", "[generate]") {
    for (const auto& kind : {"circles", "arcs", "mixed", "figure8"}) {
        CAPTURE(kind);
        const Scene clean = generate_scene(spec(kind, 10000, 21, 0.0, 0.1));
        const Scene noisy = generate_scene(spec(kind, 10000, 21, 0.5, 0.1));
        REQUIRE(noisy.points.size() == clean.points.size());
        CHECK(noisy.truth == clean.truth);
        CHECK(noisy.closed_curves == clean.closed_curves);
        CHECK(noisy.open_curves == clean.open_curves);
        const std::vector<int> deg = degrees(clean);
        const double band = 0.5 * median_edge(clean) * 1.15;
        std::size_t moved = 0;
        for (std::size_t i = 0; i < clean.points.size(); ++i) {
            const Point& a = noisy.points[i];
            const Point& b = clean.points[i];
            const double d = std::hypot(a.x - b.x, a.y - b.y);
            if (deg[i] == 0) {
                REQUIRE(d == 0.0);
            } else {
                REQUIRE(d <= band);
                moved += d > 0.0;
            }
        }
        CHECK(moved > clean.truth.size() / 2);
    }
}

TEST_CASE("tiny scenes work", "[generate]") {
    for (const auto& kind : all_kinds()) {
        for (std::size_t n = 0; n <= 24; ++n) {
            CAPTURE(kind, n);
            const Scene sc = generate_scene(spec(kind, n, n + 1, 0.3, 0.0));
            CHECK(sc.points.size() == n);
            CHECK(duplicate_count(sc) == 0);
            for (const Edge& e : sc.truth) REQUIRE((e.a < e.b && e.b < n));
        }
    }
}

TEST_CASE("invalid specs are rejected", "[generate]") {
    using Catch::Matchers::Contains;
    REQUIRE_THROWS_AS(generate_scene(spec("squares", 100)), peel::InvalidOption);
    REQUIRE_THROWS_WITH(generate_scene(spec("squares", 100)), Contains("squares") && Contains("circles") &&
                                                                  Contains("nested") && Contains("arcs") &&
                                                                  Contains("mixed") && Contains("lattice") &&
                                                                  Contains("figure8"));
    REQUIRE_THROWS_AS(generate_scene(spec("", 100)), peel::InvalidOption);
    REQUIRE_THROWS_AS(generate_scene(spec("mixed", 100, 1, 0.0, 1.0)), peel::InvalidOption);
    REQUIRE_THROWS_AS(generate_scene(spec("mixed", 100, 1, 0.0, -0.1)), peel::InvalidOption);
    REQUIRE_THROWS_AS(generate_scene(spec("mixed", 100, 1, 0.0, std::nan(""))), peel::InvalidOption);
    REQUIRE_THROWS_AS(generate_scene(spec("mixed", 100, 1, -0.5)), peel::InvalidOption);
    REQUIRE_THROWS_AS(generate_scene(spec("mixed", 100, 1, std::nan(""))), peel::InvalidOption);
    REQUIRE_THROWS_AS(generate_scene(spec("mixed", 100, 1, std::numeric_limits<double>::infinity())),
                      peel::InvalidOption);
    REQUIRE_THROWS_AS(generate_scene(spec("mixed", std::size_t{1} << 33)), peel::InvalidOption);
    REQUIRE_THROWS_WITH(generate_scene(spec("mixed", 100, 1, 0.0, 1.5)), Contains("outlier"));
    REQUIRE_THROWS_WITH(generate_scene(spec("mixed", 100, 1, -1.0)), Contains("noise"));
    REQUIRE_NOTHROW(generate_scene(spec("mixed", 100, 1, 0.0, 0.999)));
}

TEST_CASE("a rejected spec names its field and value", "[generate]") {
    // Returns the InvalidOption that generating the spec throws.
    const auto rejection = [](const SceneSpec& s) {
        try {
            generate_scene(s);
        } catch (const peel::InvalidOption& e) {
            return e;
        }
        FAIL("the spec was accepted");
        return peel::InvalidOption("", "", "");
    };
    const peel::InvalidOption kind = rejection(spec("squares", 100));
    CHECK(kind.name() == "kind");
    CHECK(kind.value() == "squares");
    CHECK(std::string(kind.what()).starts_with("unknown scene kind 'squares' (valid kinds: circles, "));
    const peel::InvalidOption outliers = rejection(spec("mixed", 100, 1, 0.0, 1.5));
    CHECK(outliers.name() == "outliers");
    CHECK(std::string(outliers.what()) == "scene outlier fraction must be in [0, 1), got 1.500000");
    CHECK(rejection(spec("mixed", 100, 1, -1.0)).name() == "noise");
    CHECK(rejection(spec("mixed", std::size_t{1} << 33)).name() == "points");
}

TEST_CASE("noisy scenes keep every point's noise-free position; clean ones do not", "[generate][noise]") {
    for (const char* kind : {"circles", "mixed", "figure8"}) {
        INFO(kind);
        const Scene plain = generate_scene(SceneSpec{kind, 5000, 4, 0.0, 0.1});
        CHECK(plain.clean.empty());
        const Scene noisy = generate_scene(SceneSpec{kind, 5000, 4, 2.0, 0.1});
        REQUIRE(noisy.clean.size() == noisy.points.size());
        CHECK(noisy.truth == plain.truth);  // the same ids and curves: noise moves points only
        // Truth edges on the clean positions are the clean samples' spacing; a point
        // moved at most the band's half-width (2 spacings) across the curve.
        std::vector<double> lengths;
        for (const Edge& e : noisy.truth)
            lengths.push_back(std::hypot(noisy.clean[e.a].x - noisy.clean[e.b].x, noisy.clean[e.a].y - noisy.clean[e.b].y));
        std::nth_element(lengths.begin(), lengths.begin() + std::ptrdiff_t(lengths.size() / 2), lengths.end());
        const double spacing = lengths[lengths.size() / 2];
        std::size_t moved = 0, beyond = 0;
        for (std::size_t i = 0; i < noisy.points.size(); ++i) {
            const double d = std::hypot(noisy.points[i].x - noisy.clean[i].x, noisy.points[i].y - noisy.clean[i].y);
            moved += d > 0;
            beyond += d > 2.5 * spacing;
        }
        CHECK(moved > noisy.truth.size() / 2);
        CHECK(beyond == 0);
    }
    CHECK(generate_scene(SceneSpec{"lattice", 5000, 4, 2.0, 0.1}).clean.empty());  // snapped: no clean twin
}
