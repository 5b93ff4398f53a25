// The spurious-chain filter: what it drops, and the same result on every path.
#include <algorithm>

#include <catch2/catch.hpp>

#include "peel/generate/scenes.hpp"
#include "peel/reconstruct.hpp"
#include "test_support.hpp"

using namespace peel;

namespace {

// Reconstruction options with the filter on.
Options filtered(unsigned tiles, std::size_t tile_points = 8192, unsigned threads = 0) {
    Options o;
    o.drop_chains = true, o.tiles = tiles, o.tile_points = tile_points, o.threads = threads;
    return o;
}

// Fraction of the output edges that are truth edges.
double precision(const std::vector<Edge>& output, const std::vector<Edge>& truth) {
    std::vector<Edge> common;
    std::set_intersection(output.begin(), output.end(), truth.begin(), truth.end(), std::back_inserter(common));
    return output.empty() ? 1.0 : double(common.size()) / double(output.size());
}

}  // namespace

TEST_CASE("chains: clean generated curves lose nothing", "[chains]") {
    for (const char* kind : {"circles", "nested", "arcs", "mixed"}) {
        const auto s = generate::generate_scene({kind, 20000, 2, 0.0, 0.0});
        const Reconstruction r = reconstruct(s.points, filtered(0));
        testing::verify_reconstruction(s.points, r);
        CHECK(r.stats.dropped_curves == 0);
        CHECK(r.edges == s.truth);
    }
}

TEST_CASE("chains: pieces joined at restored crossings are one component and stay", "[chains][crossings]") {
    const auto s = generate::generate_scene({"figure8", 20000, 2, 0.0, 0.0});
    Options o = filtered(0);
    o.theta = {StageParameter::Mode::automatic, 0.0};
    Options plain = o;
    plain.drop_chains = false;
    const Reconstruction r = reconstruct(s.points, o);
    testing::verify_reconstruction(s.points, r);
    CHECK(r.stats.dropped_curves == 0);
    CHECK(r.edges == reconstruct(s.points, plain).edges);
}

TEST_CASE("chains: outlier chains go, the curves stay, and every path agrees", "[chains][tiled]") {
    for (double outliers : {0.2, 0.6}) {
        const auto s = generate::generate_scene({"mixed", 20000, 3, 0.0, outliers});
        const Reconstruction plain = reconstruct(s.points, Options{});
        const Reconstruction global = reconstruct(s.points, filtered(1));
        testing::verify_reconstruction(s.points, global);
        CHECK(global.stats.dropped_curves > 0);
        CHECK(global.stats.output_edges + global.stats.dropped_edges == plain.stats.output_edges);
        CHECK(precision(global.edges, s.truth) > precision(plain.edges, s.truth) + 0.1);
        // Only dropped edges are missing: the kept ones are all plain output edges.
        CHECK(std::includes(plain.edges.begin(), plain.edges.end(), global.edges.begin(), global.edges.end()));
        for (std::size_t tile_points : {300, 3000})
            for (unsigned threads : {1u, 3u})
                REQUIRE(testing::same_result(global, reconstruct(s.points, filtered(0, tile_points, threads))));
        const auto perm = testing::permutation(s.points.size(), 5);
        const auto shuffled = testing::permuted(s.points, perm);
        const Reconstruction moved = reconstruct(shuffled, filtered(0, 2000));
        REQUIRE(testing::edge_geometry(shuffled, moved.edges) == testing::edge_geometry(s.points, global.edges));
    }
}
