// The tiled path equals the global path, edge for edge, on the hard cases.
#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "peel/generate/scenes.hpp"
#include "peel/reconstruct.hpp"
#include "test_support.hpp"

using namespace peel;
using testing::scene;

namespace {

// Runs the global path and the tiled path at every tile size and thread
// count given; requires identical results and valid invariants.
void require_tiled_equals_global(const std::vector<Point>& points, std::initializer_list<std::size_t> tile_sizes,
                                 std::initializer_list<unsigned> thread_counts = {1, 2, 4}) {
    Options global;
    global.path = Options::Path::global;
    const Reconstruction g = reconstruct(points, global);
    testing::verify_reconstruction(points, g);
    for (std::size_t tile_points : tile_sizes) {
        for (unsigned threads : thread_counts) {
            Options tiled;
            tiled.tile_points = tile_points;
            tiled.threads = threads;
            const Reconstruction t = reconstruct(points, tiled);
            INFO(points.size() << " points, " << tile_points << " points a tile, " << threads << " threads, "
                               << t.stats.tiling.tiles << " tiles");
            testing::verify_reconstruction(points, t);
            REQUIRE(testing::same_result(g, t));
        }
    }
}

}  // namespace

TEST_CASE("tiled equals global on every scene kind", "[tiled]") {
    for (auto kind : generate::scene_kinds()) {
        INFO(kind);
        require_tiled_equals_global(scene(kind.data(), 20000, 5), {300, 2000, 8192});
    }
}

TEST_CASE("tiled equals global with outliers and noise", "[tiled][outliers]") {
    for (double outliers : {0.2, 0.6}) require_tiled_equals_global(scene("mixed", 20000, 6, 0.0, outliers), {300, 4000});
    require_tiled_equals_global(scene("mixed", 20000, 7, 2.0, 0.05), {300, 4000});
    require_tiled_equals_global(scene("lattice", 30000, 8, 0.0, 0.3), {250, 3000});
}

TEST_CASE("tiled equals global with outliers far from everything", "[tiled][outliers]") {
    auto points = scene("circles", 10000, 9);
    for (const Point& far : {Point{-1e5, 3e4}, Point{2e5, -7e4}, Point{5e2, 9e5}}) points.push_back(far);
    require_tiled_equals_global(points, {300, 3000}, {1, 2});
    auto uniform = scene("mixed", 5000, 10, 0.0, 0.9);  // mostly outliers: big empty circles everywhere
    require_tiled_equals_global(uniform, {200, 1000}, {1, 2});
}

TEST_CASE("tiled equals global for a dense cluster inside a sparse field", "[tiled][cluster]") {
    auto points = scene("mixed", 4000, 11, 0.0, 0.95);
    for (const Point& p : scene("circles", 20000, 12)) points.push_back({500 + p.x * 1e-3, 500 + p.y * 1e-3});
    require_tiled_equals_global(points, {300, 5000}, {1, 2});
}

TEST_CASE("tiled equals global on lattices with points on tile borders", "[tiled][lattice]") {
    // 101 x 101 integer points over [0, 100]: cell borders fall on lattice lines.
    std::vector<Point> lattice;
    for (int x = 0; x <= 100; ++x)
        for (int y = 0; y <= 100; ++y) lattice.push_back({double(x), double(y)});
    const auto shuffled = testing::permuted(lattice, testing::permutation(lattice.size(), 3));
    require_tiled_equals_global(shuffled, {100, 400, 3000});
}

TEST_CASE("tiled equals global with collinear runs along tile borders", "[tiled][collinear]") {
    std::vector<Point> points = scene("arcs", 6000, 13);
    double lo = INFINITY, hi = -INFINITY;
    for (const Point& p : points) {
        lo = std::min(lo, p.x);
        hi = std::max(hi, p.x);
    }
    for (int line = 0; line <= 8; ++line)
        for (int k = 0; k < 300; ++k) points.push_back({lo + (hi - lo) * line / 8.0, lo + (hi - lo) * k / 300.0});
    require_tiled_equals_global(points, {200, 2000}, {1, 2});
}

TEST_CASE("tiled equals global with duplicates, empty tiles and tiny inputs", "[tiled][degenerate]") {
    auto points = scene("nested", 8000, 14);
    const std::size_t n = points.size();
    for (std::size_t i = 0; i < n; i += 5) points.push_back(points[i]);
    require_tiled_equals_global(points, {200, 3000}, {1, 2});
    // Two far clusters: every tile between them is empty.
    std::vector<Point> two;
    for (const Point& p : scene("circles", 3000, 15)) {
        two.push_back(p);
        two.push_back({p.x + 1e5, p.y + 1e5});
    }
    require_tiled_equals_global(two, {200, 2000}, {1, 2});
    for (std::size_t k : {0, 1, 2, 3, 4, 7}) require_tiled_equals_global(scene("mixed", k, 16), {1, 300}, {1});
    std::vector<Point> collinear;
    for (int i = 0; i < 500; ++i) collinear.push_back({i * 0.5, i * 0.25});
    require_tiled_equals_global(collinear, {50}, {1, 2});
}

TEST_CASE("tiled equals global for tiny and huge coordinates", "[tiled][scale]") {
    const auto base = scene("mixed", 6000, 17, 0.0, 0.1);
    // 2^-180 and 2^225 keep every coordinate inside the in-circle filter's safe
    // range (the tiles skip its per-call check there); the others fall outside it.
    for (double s : {0x1p-180, 0x1p225, 1e-150, 1e150, 1e-300, 1e300}) {
        std::vector<Point> scaled;
        for (const Point& p : base) scaled.push_back({p.x * s, p.y * s});
        INFO("scale " << s);
        require_tiled_equals_global(scaled, {300}, {2});
    }
}

TEST_CASE("edges_ready is handed the final edges once on every path, and what it throws comes out", "[tiled][api]") {
    const std::vector<Point> points = scene("mixed", 20000, 31, 0.0, 0.2);
    const StageParameter automatic{StageParameter::Mode::automatic, 0.0};
    std::vector<Options> runs(9);
    runs[0].path = Options::Path::global;
    runs[1].tile_points = 500;
    runs[2].threads = 1;
    runs[3].theta = automatic;
    runs[4].drop_chains = true;
    runs[5].mu = automatic;
    runs[6].path = Options::Path::global;
    runs[6].mu = automatic;
    runs[6].drop_chains = true;
    // μ that simplifies vertices away: the inner runs see renumbered subsets and must not hand theirs over.
    const StageParameter twice_spacing{StageParameter::Mode::spacing_multiple, 2.0};
    runs[7].mu = twice_spacing;
    runs[8].mu = twice_spacing;
    runs[8].path = Options::Path::global;
    for (std::size_t k = 0; k < runs.size(); ++k) {
        Options options = runs[k];
        std::size_t calls = 0;
        std::vector<Edge> handed;
        options.edges_ready = [&](std::span<const Edge> edges) {
            ++calls;
            handed.assign(edges.begin(), edges.end());
        };
        const Reconstruction r = reconstruct(points, options);
        INFO("run " << k);
        if (options.mu.mode == StageParameter::Mode::spacing_multiple) CHECK(r.stats.mu.simplified_away > 0);
        CHECK(calls == 1);
        CHECK(handed == r.edges);
        CHECK(std::is_sorted(handed.begin(), handed.end()));
    }
    for (unsigned tiles : {0u, 1u}) {
        Options failing;
        set_tiles(failing, tiles);
        failing.edges_ready = [](std::span<const Edge>) { throw std::runtime_error("sink failed"); };
        REQUIRE_THROWS_WITH(reconstruct(points, failing), "sink failed");
    }
}
