// Determinism of the peel command: the same bytes for every thread count, tile
// size and repeated run in every output format, and the same geometry for any
// input order.
#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "peel/io/text_reader.hpp"
#include "test_support.hpp"

using peel::Point;
using peel::testing::lines_of;
using peel::testing::read_file;
using peel::testing::shell_quoted;
using peel::testing::run_peel;
using peel::testing::temp_path;
using peel::testing::write_file;

namespace {


constexpr const char* kFormats[] = {"edges", "geojson", "geojsonl", "wkt", "csv", "svg", "obj", "ply"};

// Generates a scene and returns the .xy path.
std::string scene(const std::string& name, const std::string& spec) {
    const std::string prefix = temp_path(name);
    const auto r = run_peel("generate " + spec + " -q -o " + shell_quoted(prefix));
    REQUIRE(r.exit_code == 0);
    return prefix + ".xy";
}

// Runs reconstruct and returns the output bytes.
std::string reconstruct_bytes(const std::string& input, const std::string& out, const std::string& options) {
    const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " -q " + options);
    INFO(options << ": " << r.output);
    REQUIRE(r.exit_code == 0);
    return read_file(out);
}

// Checks that every option set writes the bytes of the global single-thread run, in every format.
void check_same_bytes(const std::string& input, const std::string& name, const std::vector<std::string>& runs) {
    for (const char* ext : kFormats) {
        const std::string out = temp_path(name + "_out." + ext);
        const std::string golden = reconstruct_bytes(input, out, "--tiles 1 --threads 1");
        REQUIRE(golden.size() > 100);
        for (const std::string& options : runs) {
            INFO(ext << " with " << options);
            CHECK(reconstruct_bytes(input, out, options) == golden);
        }
    }
}

// Output edges as sorted coordinate pairs, read from an .edges file and its input.
std::vector<std::pair<Point, Point>> edge_geometry_of(const std::string& input, const std::string& edges_file) {
    const std::vector<Point> points = peel::io::read_text_points(input);
    std::vector<peel::Edge> edges;
    std::istringstream in(read_file(edges_file));
    for (peel::PointId a, b; in >> a >> b;) edges.push_back({a, b});
    return peel::testing::edge_geometry(points, edges);
}

// Writes the lines of input in the order of a seeded permutation; returns the path.
std::string shuffled_copy(const std::string& input, const std::string& name, std::uint64_t seed) {
    const std::vector<std::string> lines = lines_of(read_file(input));
    const auto perm = peel::testing::permutation(lines.size(), seed);
    std::string text;
    for (peel::PointId i : perm) text += lines[i] + "\n";
    const std::string path = temp_path(name + "_shuffled_" + std::to_string(seed) + ".xy");
    write_file(path, text);
    return path;
}

}  // namespace

TEST_CASE("every thread count and tile size writes the same bytes in every format", "[determinism][cli]") {
    const std::string input = scene("det_mixed", "mixed --points 4000 --seed 11 --noise 0.3 --outliers 0.05");
    std::vector<std::string> runs;
    for (const char* threads : {"1", "2", "4", "8"})
        for (const char* tiles : {"--tile-points 200", "--tile-points 2000", "", "--tiles 1"})
            runs.push_back(std::string("--threads ") + threads + " " + tiles);
    check_same_bytes(input, "det_mixed", runs);
}

TEST_CASE("a lattice with cocircular points writes the same bytes on every path", "[determinism][cli]") {
    const std::string input = scene("det_lattice", "lattice --points 3000 --seed 5");
    check_same_bytes(input, "det_lattice", {"--threads 8 --tile-points 200", "--threads 2", "--threads 3 --tiles 9"});
}

TEST_CASE("repeated runs write the same bytes", "[determinism][cli]") {
    const std::string input = scene("det_repeat", "nested --points 5000 --seed 2");
    for (const char* ext : kFormats) {
        const std::string out = temp_path(std::string("det_repeat_out.") + ext);
        const std::string first = reconstruct_bytes(input, out, "--tile-points 200");
        for (int run = 0; run < 4; ++run) CHECK(reconstruct_bytes(input, out, "--tile-points 200") == first);
    }
}

TEST_CASE("a shuffled input gives the same edges between the same coordinates", "[determinism][cli]") {
    const std::string spec = GENERATE(as<std::string>{}, "mixed --points 4000 --seed 3 --outliers 0.05",
                                      "lattice --points 2500 --seed 8", "figure8 --points 2000 --seed 1");
    const std::string input = scene("det_order", spec);
    const std::string out = temp_path("det_order_out.edges");
    reconstruct_bytes(input, out, "--tiles 1");
    const auto expected = edge_geometry_of(input, out);
    REQUIRE(expected.size() > 1000);
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        const std::string shuffled = shuffled_copy(input, "det_order", seed);
        for (const char* options : {"--tiles 1", "--tile-points 200 --threads 2", ""}) {
            INFO(spec << ", shuffle " << seed << ", " << options);
            reconstruct_bytes(shuffled, out, options);
            CHECK(edge_geometry_of(shuffled, out) == expected);
        }
    }
}
