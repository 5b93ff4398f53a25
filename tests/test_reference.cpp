// The engine against the plain reference implementation of docs/design.md (Semantics).
#include <cstdlib>
#include <filesystem>

#include <catch2/catch.hpp>

#include "peel/generate/scenes.hpp"
#include "peel/io/text_reader.hpp"
#include "peel/reconstruct.hpp"
#include "reference_peel.hpp"
#include "test_support.hpp"

using namespace peel;

namespace {

// Engine edges (global and tiled path) equal reference edges, and the invariants hold.
void check_against_reference(const std::vector<Point>& points, std::size_t tile_points = 500) {
    Options global;
    global.path = Options::Path::global;
    const Reconstruction r = reconstruct(points, global);
    testing::verify_reconstruction(points, r);
    REQUIRE(r.edges == testing::reference_edges(points));
    Options tiled;
    tiled.tile_points = tile_points;
    const Reconstruction t = reconstruct(points, tiled);
    testing::verify_reconstruction(points, t);
    REQUIRE(testing::same_result(r, t));
}

// The point count of the big reference runs: PEEL_REFERENCE_POINTS or a default.
std::size_t big_point_count(std::size_t fallback) {
    const char* env = std::getenv("PEEL_REFERENCE_POINTS");
    return env ? std::strtoull(env, nullptr, 10) : fallback;
}

}  // namespace

TEST_CASE("engine equals the reference on every public input", "[reference][public]") {
    const std::filesystem::path root = std::filesystem::path(PEEL_SHARED_DIR) / "benchmark-data";
    if (!std::filesystem::exists(root)) {
        WARN("no benchmark-data beside the project: skipped");
        return;
    }
    std::size_t files = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
        const auto ext = entry.path().extension();
        if (!entry.is_regular_file() || (ext != ".txt" && ext != ".xy" && ext != ".p2d" && ext != ".xym")) continue;
        if (entry.path().filename().string().starts_with("LICENSE")) continue;
        INFO(entry.path().string());
        check_against_reference(io::read_text_points(entry.path().string()), 64);
        ++files;
    }
    CHECK(files > 100);
}

TEST_CASE("engine equals the reference on small random and tied inputs", "[reference]") {
    for (std::uint64_t seed = 1; seed <= 30; ++seed) {
        const char* kind = generate::scene_kinds()[seed % generate::scene_kinds().size()].data();
        const auto scene = generate::generate_scene({kind, 50 + seed * 37, seed, 0.3 * static_cast<double>(seed % 3), 0.1 * static_cast<double>(seed % 4)});
        INFO(kind << " seed " << seed);
        check_against_reference(scene.points);
    }
}

TEST_CASE("engine equals the reference on large generated scenes", "[reference][large]") {
    const std::size_t n = big_point_count(400000);
    struct Case { const char* kind; double noise, outliers; };
    for (const Case& c : {Case{"mixed", 0.0, 0.3}, Case{"mixed", 1.5, 0.05}, Case{"lattice", 0.0, 0.1}}) {
        INFO(c.kind << " noise " << c.noise << " outliers " << c.outliers << " n " << n);
        check_against_reference(generate::generate_scene({c.kind, n, 7, c.noise, c.outliers}).points, 8192);
    }
}
