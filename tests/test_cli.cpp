// The peel command: formats, exit codes, messages, reports, no partial output.
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>

#include <catch2/catch.hpp>

#include "binary_fixtures.hpp"
#include "peel/io/ply_reader.hpp"
#include "peel/io/text_reader.hpp"
#include "peel/io/writers.hpp"
#include "test_support.hpp"

using peel::testing::read_file;
using peel::testing::shell_quoted;
using peel::testing::run_peel;
using peel::testing::temp_path;
using peel::testing::write_file;

namespace {


// Generates a small scene and returns the .xy path.
std::string small_scene(const std::string& name) {
    const std::string prefix = temp_path(name);
    const auto r = run_peel("generate mixed --points 3000 --seed 4 -q -o " + shell_quoted(prefix));
    REQUIRE(r.exit_code == 0);
    return prefix + ".xy";
}

// Runs reconstruct on inputs to out with extra options; returns the output bytes.
std::string reconstruct_bytes(const std::string& inputs, const std::string& out, const std::string& options = "") {
    std::filesystem::remove(out);
    const auto r = run_peel("reconstruct " + inputs + " -o " + shell_quoted(out) + " -q " + options);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    return read_file(out);
}

constexpr const char* kProgressLine = "0...10...20...30...40...50...60...70...80...90...100 - done.\n";

}  // namespace

TEST_CASE("reconstruct writes every format and the edges match the truth", "[cli]") {
    const std::string input = small_scene("cli_scene");
    for (const char* ext : {"edges", "geojson", "wkt", "csv", "svg", "geojsonl", "obj", "ply"}) {
        const std::string out = temp_path(std::string("cli_out.") + ext);
        std::filesystem::remove(out);
        const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " -q");
        INFO(r.output);
        CHECK(r.exit_code == 0);
        CHECK(r.output.empty());
        CHECK(std::filesystem::file_size(out) > 0);
    }
    CHECK(read_file(temp_path("cli_out.edges")) == read_file(temp_path("cli_scene.edges")));
}

TEST_CASE("the format option overrides the extension and the report is JSON", "[cli]") {
    const std::string input = small_scene("cli_fmt");
    const std::string out = temp_path("cli_fmt_out.txt");
    const std::string report = temp_path("cli_fmt_report.json");
    const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " --format edges --report " + shell_quoted(report));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.find("output edges") != std::string::npos);
    CHECK(read_file(out) == read_file(temp_path("cli_fmt.edges")));
    const std::string json = read_file(report);
    for (const char* key : {"\"points_read\": 3000", "\"duplicates\"", "\"vertices\"", "\"delaunay_edges\"",
                            "\"step1_edges\"", "\"output_edges\"", "\"closed_curves\"", "\"open_curves\"",
                            "\"holes\"", "\"isolated_points\"", "\"tiles\"", "\"read\"", "\"total\""})
        CHECK(json.find(key) != std::string::npos);
}

TEST_CASE("the tiled default, the global path and any thread count write the same bytes", "[cli][tiled]") {
    const std::string input = small_scene("cli_paths");
    for (const char* options : {"--tiles 1", "", "--threads 1 --tile-points 200", "--threads 2 --tiles 7"}) {
        for (const char* ext : {"edges", "geojson", "csv"}) {
            const std::string out = temp_path(std::string("cli_paths_out.") + ext);
            const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " -q " + options);
            INFO(options << " " << r.output);
            REQUIRE(r.exit_code == 0);
            const std::string bytes = read_file(out);
            const std::string golden = temp_path(std::string("cli_paths_golden.") + ext);
            if (std::string(options) == "--tiles 1") write_file(golden, bytes);
            CHECK(bytes == read_file(golden));
        }
    }
}

TEST_CASE("usage errors exit with 2", "[cli][errors]") {
    const std::string input = small_scene("cli_usage");
    CHECK(run_peel("").exit_code == 2);
    CHECK(run_peel("frobnicate").exit_code == 2);
    CHECK(run_peel("reconstruct " + shell_quoted(input)).exit_code == 2);
    CHECK(run_peel("reconstruct " + shell_quoted(input) + " -o x.unknown").exit_code == 2);
    CHECK(run_peel("reconstruct " + shell_quoted(input) + " -o x.edges --format nope").exit_code == 2);
    CHECK(run_peel("reconstruct " + shell_quoted(input) + " -o x.edges --bogus").exit_code == 2);
    CHECK(run_peel("reconstruct " + shell_quoted(input) + " -o x.edges --tiles abc").exit_code == 2);
    CHECK(run_peel("reconstruct " + shell_quoted(input) + " -o x.edges --tile-points 0").exit_code == 2);
    CHECK(run_peel("reconstruct " + shell_quoted(input) + " -o x.edges --threads").exit_code == 2);
    CHECK(run_peel("reconstruct " + shell_quoted(input) + " -o x.edges --jump-ratio 0.5").exit_code == 2);
    CHECK(run_peel("reconstruct " + shell_quoted(input) + " -o x.edges --jump-ratio inf").exit_code == 2);
    CHECK(run_peel("generate nosuchscene -o " + shell_quoted(temp_path("g"))).exit_code == 2);
    CHECK(run_peel("generate mixed --points -5 -o " + shell_quoted(temp_path("g"))).exit_code == 2);
    const auto help = run_peel("reconstruct --help");
    CHECK(help.exit_code == 0);
    CHECK(help.output.find("--tiles") != std::string::npos);
}

TEST_CASE("help texts print io's formats and the chain filter's limits; batch takes the per-input options", "[cli]") {
    const std::string help = run_peel("help reconstruct").output;
    for (const peel::io::Format format : peel::io::formats()) {
        const std::string name(peel::io::format_name(format));
        INFO(name);
        CHECK(help.find(format == peel::io::Format::ogr ? "ogr:DRIVER" : " " + name) != std::string::npos);
    }
    CHECK(help.find("fewer than " + std::to_string(peel::kChainMinVertices) + " vertices") != std::string::npos);
    const std::string unknown = run_peel("reconstruct x.xy -o x.edges --format nope").output;
    CHECK(unknown.find("(edges, geojson, geojsonl, wkt, csv, svg, png, obj, ply, gpkg, shp, fgb, ogr:DRIVER)") !=
          std::string::npos);
    const std::string batch = run_peel("help batch").output;
    for (const char* option : {"--format F", "--crs", "--size", "--tmp", "--tiles", "--mu", "--no-refine", "--plain"})
        CHECK(batch.find(option) != std::string::npos);
    for (const char* option : {"--stream", "--memory", "--block-points", "--output"})
        CHECK(batch.find(option) == std::string::npos);
}

TEST_CASE("bad input exits with 1, names file and line, and leaves no output", "[cli][errors]") {
    const std::string bad = temp_path("cli_bad.xy");
    write_file(bad, "1 2\n3 4\nfoo 5\n");
    const std::string out = temp_path("cli_bad_out.edges");
    std::filesystem::remove(out);
    const auto r = run_peel("reconstruct " + shell_quoted(bad) + " -o " + shell_quoted(out));
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("cli_bad.xy:3: expected a number, got \"foo\"") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));

    write_file(bad, "1 2\nnan 4\n");
    const auto nan = run_peel("reconstruct " + shell_quoted(bad) + " -o " + shell_quoted(out));
    CHECK(nan.exit_code == 1);
    CHECK(nan.output.find("cli_bad.xy:2:") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));

    peel::testing::LasSpec spec;
    spec.xs = spec.ys = {1, 2, 3};
    const std::string laz = temp_path("cli_bad.laz");
    write_file(laz, peel::testing::las_file(spec));
    const auto refused = run_peel("reconstruct " + shell_quoted(laz) + " -o " + shell_quoted(out));
    CHECK(refused.exit_code == 1);
    CHECK(refused.output.find("cli_bad.laz: LAZ (compressed LAS) is not supported (the file name ends in .laz); "
                              "decompress it first, e.g. with laszip or pdal translate") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));

    const auto missing = run_peel("reconstruct " + shell_quoted(temp_path("no_such_file.xy")) + " -o " + shell_quoted(out));
    CHECK(missing.exit_code == 1);
    CHECK(missing.output.find("no_such_file.xy") != std::string::npos);
}

TEST_CASE("an unwritable output path is a clear error and an old file survives", "[cli][errors]") {
    const std::string input = small_scene("cli_unwritable");
    const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o /nonexistent-folder/out.edges");
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("/nonexistent-folder/out.edges") != std::string::npos);

    const std::string bad = temp_path("cli_bad2.xy");
    write_file(bad, "1 2\n3 x\n");
    const std::string keep = temp_path("cli_keep.edges");
    write_file(keep, "old\n");
    CHECK(run_peel("reconstruct " + shell_quoted(bad) + " -o " + shell_quoted(keep)).exit_code == 1);
    CHECK(read_file(keep) == "old\n");
    for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(keep).parent_path()))
        CHECK(entry.path().string().find(".peel-tmp-") == std::string::npos);
}

TEST_CASE("mu and theta: parsed, reported, and the same bytes on every path", "[cli][noise]") {
    const std::string prefix = temp_path("cli_noisy");
    REQUIRE(run_peel("generate figure8 --points 4000 --noise 1.5 --seed 2 -q -o " + shell_quoted(prefix)).exit_code == 0);
    const std::string input = prefix + ".xy";
    std::string first;
    for (const char* options : {"--tiles 1", "", "--threads 1 --tile-points 300"}) {
        const std::string out = temp_path("cli_noisy_out.edges");
        const std::string report = temp_path("cli_noisy_report.json");
        const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " --mu auto --theta auto --report " +
                                shell_quoted(report) + " " + options);
        INFO(r.output);
        REQUIRE(r.exit_code == 0);
        CHECK(r.output.find("noise detected; mu ") != std::string::npos);
        CHECK(r.output.find("peel: crossings: theta ") != std::string::npos);
        const std::string json = read_file(report);
        for (const char* key : {"\"flower_vertices\"", "\"noise_detected\": true", "\"centres\"", "\"theta\"",
                                "\"junctions\"", "\"loose_ends\""})
            CHECK(json.find(key) != std::string::npos);
        if (first.empty()) first = read_file(out);
        else CHECK(read_file(out) == first);
    }
}

TEST_CASE("drop-chains: outliers reported, and the same bytes on every path", "[cli][chains]") {
    const std::string prefix = temp_path("cli_outliers");
    const std::string scene = "generate mixed --points 6000 --outliers 0.6 --seed 1 -q -o ";
    REQUIRE(run_peel(scene + shell_quoted(prefix)).exit_code == 0);
    std::string first;
    for (const char* options : {"--tiles 1", "", "--threads 1 --tile-points 300"}) {
        const std::string out = temp_path("cli_outliers_out.csv");
        const std::string report = temp_path("cli_outliers_report.json");
        const auto r = run_peel("reconstruct " + shell_quoted(prefix + ".xy") + " -o " + shell_quoted(out) +
                                " --drop-chains --report " + shell_quoted(report) + " " + options);
        INFO(r.output);
        REQUIRE(r.exit_code == 0);
        CHECK(r.output.find("chains dropped (") != std::string::npos);
        CHECK(r.output.find("taken out as outliers in ") != std::string::npos);
        const std::string json = read_file(report);
        for (const char* key : {"\"dropped_curves\"", "\"outliers\"", "\"outlier_rounds\""})
            CHECK(json.find(key) != std::string::npos);
        CHECK(json.find("\"outliers\": 0,") == std::string::npos);
        if (first.empty()) first = read_file(out);
        else CHECK(read_file(out) == first);
    }
}

TEST_CASE("simplify writes the retained points with ids and roles", "[cli][noise]") {
    const std::string prefix = temp_path("cli_simplify");
    REQUIRE(run_peel("generate circles --points 3000 --noise 2 --seed 3 -q -o " + shell_quoted(prefix)).exit_code == 0);
    const std::string out = temp_path("cli_simplify_out.txt");
    const auto r = run_peel("simplify " + shell_quoted(prefix + ".xy") + " -o " + shell_quoted(out) + " --mu 4x");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.find("points simplified away") != std::string::npos);
    const std::string text = read_file(out);
    REQUIRE(text.rfind("x y id role\n", 0) == 0);
    CHECK(text.find(" centre\n") != std::string::npos);
    CHECK(text.find(" kept\n") == std::string::npos);  // the simplified set is the centres (docs/design.md §7)
    const auto kept = run_peel("simplify " + shell_quoted(prefix + ".xy") + " -o " + shell_quoted(out) +
                               " --mu 4x --keep-uncovered");
    REQUIRE(kept.exit_code == 0);
    CHECK(kept.output.find("uncovered kept") != std::string::npos);
    CHECK(read_file(out).find(" kept\n") != std::string::npos);
    // The retained points read back as a point file (the header names x and y).
    const std::string again = temp_path("cli_simplify_again.edges");
    CHECK(run_peel("reconstruct " + shell_quoted(out) + " -o " + shell_quoted(again) + " -q").exit_code == 0);
}

TEST_CASE("mu: the curve formats hold the refined curve, the edge formats the coarse edges; --no-refine", "[cli][noise]") {
    const std::string prefix = temp_path("cli_refine");
    REQUIRE(run_peel("generate circles --points 4000 --noise 3 --seed 2 -q -o " + shell_quoted(prefix)).exit_code == 0);
    const std::string input = shell_quoted(prefix + ".xy");
    const std::string refined = reconstruct_bytes(input, temp_path("cli_refine.csv"), "--mu auto");
    const std::string coarse = reconstruct_bytes(input, temp_path("cli_refine.csv"), "--mu auto --no-refine");
    CHECK(refined != coarse);
    // Refined vertices are numbered after the 4000 input points; the coarse ones are input ids.
    CHECK(refined.find(",4000,") != std::string::npos);
    CHECK(coarse.find(",4000,") == std::string::npos);
    CHECK(reconstruct_bytes(input, temp_path("cli_refine.edges"), "--mu auto") ==
          reconstruct_bytes(input, temp_path("cli_refine.edges"), "--mu auto --no-refine"));
    const auto r = run_peel("reconstruct " + input + " -o " + shell_quoted(temp_path("cli_refine.geojson")) + " --mu auto");
    CHECK(r.output.find("curves refined onto the band's middle") != std::string::npos);
    // Regression: the picture counted (and dotted) the refined vertices as input points.
    const std::string svg = reconstruct_bytes(input, temp_path("cli_refine.svg"), "--mu auto");
    CHECK(svg.find(">4000 input points<") != std::string::npos);
    CHECK(svg == reconstruct_bytes(input, temp_path("cli_refine.svg"), "--mu auto --tiles 1"));
}

TEST_CASE("mu and theta: bad values are usage errors", "[cli][errors][noise]") {
    const std::string input = small_scene("cli_bad_mu");
    const std::string out = temp_path("cli_bad_mu.edges");
    for (const char* options : {"--mu -3", "--mu abc", "--mu 4y", "--theta 2x", "--theta nan", "--mu"}) {
        const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " " + options);
        INFO(options << ": " << r.output);
        CHECK(r.exit_code == 2);
        CHECK(r.output.find("peel: ") != std::string::npos);
    }
    const auto r = run_peel("simplify " + shell_quoted(input) + " -o " + shell_quoted(out));
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("--mu") != std::string::npos);
}

TEST_CASE("evaluate scores the truth against itself and a copy with one edge removed", "[cli][evaluate]") {
    const std::string prefix = temp_path("cli_eval");
    REQUIRE(run_peel("generate circles --points 400 --seed 3 -q -o " + shell_quoted(prefix)).exit_code == 0);
    const std::string truth = read_file(prefix + ".edges");
    const auto edges = static_cast<std::size_t>(std::count(truth.begin(), truth.end(), '\n'));
    REQUIRE(edges > 100);
    const auto perfect = run_peel("evaluate --points " + shell_quoted(prefix + ".xy") + " --truth " + shell_quoted(prefix + ".edges") +
                                  " " + shell_quoted(prefix + ".edges") + " --json");
    INFO(perfect.output);
    REQUIRE(perfect.exit_code == 0);
    CHECK(perfect.output.find("\"precision\": 1, \"recall\": 1, \"f1\": 1") != std::string::npos);
    CHECK(perfect.output.find("\"hausdorff\": 0, \"rms\": 0") != std::string::npos);

    const std::string minus_one = prefix + ".minus1.edges";
    write_file(minus_one, truth.substr(truth.find('\n') + 1));
    const auto r = run_peel("evaluate -p " + shell_quoted(prefix + ".xy") + " -t " + shell_quoted(prefix + ".edges") + " " + shell_quoted(minus_one));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    char expected[64];
    std::snprintf(expected, sizeof expected, "recall %.6g ", static_cast<double>(edges - 1) / static_cast<double>(edges));
    CHECK(r.output.find(expected) != std::string::npos);
    CHECK(r.output.find("precision 1 ") != std::string::npos);
    CHECK(r.output.find("matched " + std::to_string(edges - 1)) != std::string::npos);
}

TEST_CASE("evaluate: usage errors exit 2, bad files exit 1 naming file and line", "[cli][evaluate][errors]") {
    const std::string prefix = temp_path("cli_eval_err");
    REQUIRE(run_peel("generate circles --points 200 --seed 1 -q -o " + shell_quoted(prefix)).exit_code == 0);
    const std::string xy = shell_quoted(prefix + ".xy"), truth = shell_quoted(prefix + ".edges");
    CHECK(run_peel("evaluate --points " + xy + " --truth " + truth).exit_code == 2);
    CHECK(run_peel("evaluate --truth " + truth + " " + truth).exit_code == 2);
    CHECK(run_peel("evaluate --points " + xy + " " + truth).exit_code == 2);
    CHECK(run_peel("evaluate --points " + xy + " --truth " + truth + " " + truth + " --bogus").exit_code == 2);
    const auto help = run_peel("help evaluate");
    CHECK(help.exit_code == 0);
    CHECK(help.output.find("--truth") != std::string::npos);

    const auto missing = run_peel("evaluate --points " + xy + " --truth " + truth + " " + shell_quoted(temp_path("nope.edges")));
    CHECK(missing.exit_code == 1);
    CHECK(missing.output.find("nope.edges: cannot open") != std::string::npos);

    const std::string bad = temp_path("cli_eval_bad.edges");
    write_file(bad, "0 1\n1 2\n3 200\n");
    const auto range = run_peel("evaluate --points " + xy + " --truth " + truth + " " + shell_quoted(bad));
    CHECK(range.exit_code == 1);
    CHECK(range.output.find("cli_eval_bad.edges:3: point id 200 out of range (the point file has 200 points)") !=
          std::string::npos);

    write_file(bad, "0 1\nzero 2\n");
    const auto word = run_peel("evaluate --points " + xy + " --truth " + shell_quoted(bad) + " " + truth);
    CHECK(word.exit_code == 1);
    CHECK(word.output.find("cli_eval_bad.edges:2: expected a point id") != std::string::npos);
}

TEST_CASE("a .ply, .npy or .las input writes the same bytes as the same points as text", "[cli][readers]") {
    const std::string xy = small_scene("cli_bin");
    const std::vector<peel::Point> points = peel::io::read_text_points(xy);
    const std::string npy = temp_path("cli_bin.npy");
    write_file(npy, peel::testing::npy_file("<f8", "(" + std::to_string(points.size()) + ", 2)", false, 1,
                                            peel::testing::npy_rows(points, 2)));
    const std::string ply = temp_path("cli_bin.ply");
    write_file(ply, peel::testing::ply_file(points, false));
    peel::testing::LasSpec spec;
    spec.minor = 4;
    spec.format = 6;
    spec.wide_count = true;
    spec.scale[0] = spec.scale[1] = 0.001;
    spec.offset[0] = spec.offset[1] = 100.0;
    for (const auto& p : points) {
        spec.xs.push_back(static_cast<std::int32_t>(std::lround((p.x - 100.0) / 0.001)));
        spec.ys.push_back(static_cast<std::int32_t>(std::lround((p.y - 100.0) / 0.001)));
    }
    const std::string las = temp_path("cli_bin.las");
    write_file(las, peel::testing::las_file(spec));
    const std::string las_xy = temp_path("cli_bin_las.xy");
    peel::io::write_points(las_xy, peel::testing::las_points(spec));
    for (const char* ext : {"edges", "geojson", "ply"}) {
        INFO(ext);
        const std::string out = temp_path(std::string("cli_bin_out.") + ext);
        const std::string golden = reconstruct_bytes(shell_quoted(xy), out);
        CHECK(reconstruct_bytes(shell_quoted(npy), out) == golden);
        CHECK(reconstruct_bytes(shell_quoted(ply), out) == golden);
        const std::string from_las = reconstruct_bytes(shell_quoted(las_xy), out);
        CHECK(reconstruct_bytes(shell_quoted(las), out) == from_las);
        if (std::string_view(ext) == "geojson") continue;
        // The streaming path reads LAS and binary PLY records in pieces.
        CHECK(reconstruct_bytes(shell_quoted(las), out, "--stream --block-points 300") == from_las);
        CHECK(reconstruct_bytes(shell_quoted(ply), out, "--stream --block-points 300") == golden);
    }
}

TEST_CASE("several inputs are read in order and ids continue across them", "[cli][readers]") {
    const std::string xy = small_scene("cli_multi");
    const std::vector<peel::Point> points = peel::io::read_text_points(xy);
    const std::size_t half = points.size() / 2;
    const std::vector<peel::Point> first(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(half));
    const std::vector<peel::Point> second(points.begin() + static_cast<std::ptrdiff_t>(half), points.end());
    const std::string a = temp_path("cli_multi_a.xy");
    peel::io::write_points(a, first);
    const std::string b = temp_path("cli_multi_b.npy");
    write_file(b, peel::testing::npy_file("<f8", "(" + std::to_string(second.size()) + ", 3)", false, 2,
                                          peel::testing::npy_rows(second, 3)));
    const std::string out = temp_path("cli_multi_out.edges");
    CHECK(reconstruct_bytes(shell_quoted(a) + " " + shell_quoted(b), out) == read_file(temp_path("cli_multi.edges")));
    const std::string report = temp_path("cli_multi_report.json");
    reconstruct_bytes(shell_quoted(a) + " " + shell_quoted(b), out, "--report " + shell_quoted(report));
    CHECK(read_file(report).find("\"inputs\": [" + std::string("\"") + a + "\", \"" + b + "\"]") != std::string::npos);

    std::filesystem::remove(out);
    const auto missing = run_peel("reconstruct " + shell_quoted(a) + " " + shell_quoted(temp_path("cli_multi_none.npy")) + " -o " + shell_quoted(out));
    CHECK(missing.exit_code == 1);
    CHECK(missing.output.find("cli_multi_none.npy: cannot open") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK(run_peel("reconstruct -o " + shell_quoted(out)).exit_code == 2);
}

TEST_CASE("the progress line is GDAL-style, forced by --progress, off by default off a terminal", "[cli][progress]") {
    const std::string input = small_scene("cli_progress");
    const std::string out = temp_path("cli_progress_out.edges");
    const auto forced = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " -q --progress");
    CHECK(forced.exit_code == 0);
    CHECK(forced.output == kProgressLine);
    const auto plain = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out));
    CHECK(plain.exit_code == 0);
    CHECK(plain.output.find("0...10") == std::string::npos);
    CHECK(plain.output.find("output edges") != std::string::npos);
    CHECK(run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " -q").output.empty());

    const std::string bad = temp_path("cli_progress_bad.xy");
    write_file(bad, "1 2\nfoo 3\n");
    const auto failed = run_peel("reconstruct " + shell_quoted(bad) + " -o " + shell_quoted(out) + " --progress");
    CHECK(failed.exit_code == 1);
    CHECK(failed.output == "0\npeel: " + bad + ":2: expected a number, got \"foo\"\n");
}

TEST_CASE("the streaming path writes the in-memory bytes from text, NPY and several files", "[cli][stream]") {
    const std::string prefix = temp_path("cli_stream");
    REQUIRE(run_peel("generate mixed --points 40000 --outliers 0.1 --seed 31 -q -o " + shell_quoted(prefix)).exit_code == 0);
    REQUIRE(run_peel("generate mixed --points 40000 --outliers 0.1 --seed 31 --npy --no-truth -q -o " +
                     shell_quoted(prefix)).exit_code == 0);
    const std::string text = shell_quoted(prefix + ".xy"), npy = shell_quoted(prefix + ".npy");
    const std::string out = temp_path("cli_stream_out.edges");
    const std::string memory = reconstruct_bytes(text, out);
    CHECK(reconstruct_bytes(text, out, "--stream --block-points 3000") == memory);
    CHECK(reconstruct_bytes(npy, out, "--stream --block-points 5000 --threads 1") == memory);
    // Too big for a 1 MiB budget: streams by itself, and says so in the report.
    const std::string report = temp_path("cli_stream_report.json");
    CHECK(reconstruct_bytes(npy, out, "--memory 1 --report " + shell_quoted(report)) == memory);
    CHECK(read_file(report).find("\"path\": \"streaming\"") != std::string::npos);
    // .obj and .ply stream too: the points as the first pass reads them, then the edges (and
    // the .ply header, reserved at the start, written over with the counts at the end);
    // the curve formats from the curves assembled and nested out of core.
    for (const char* ext : {"obj", "ply", "csv", "geojsonl", "geojson", "wkt"}) {
        INFO(ext);
        const std::string both = temp_path(std::string("cli_stream_out.") + ext);
        const std::string in_memory = reconstruct_bytes(npy, both);
        CHECK(reconstruct_bytes(npy, both, "--tiles 1") == in_memory);
        CHECK(reconstruct_bytes(npy, both, "--stream --block-points 4000") == in_memory);
        CHECK(reconstruct_bytes(text, both, "--stream --block-points 3000 --threads 1") == in_memory);
    }
    CHECK(peel::io::read_ply_points(temp_path("cli_stream_out.ply")) == peel::io::read_text_points(prefix + ".xy"));
    // Ids continue across files on the streaming path too.
    for (const char* ext : {"edges", "ply"}) {
        const std::string two = temp_path(std::string("cli_stream_two.") + ext);
        const std::string in_memory = reconstruct_bytes(text + " " + npy, two);
        CHECK(reconstruct_bytes(text + " " + npy, two, "--stream --block-points 4000") == in_memory);
    }
}

TEST_CASE("the streaming path refuses what it cannot do and names bad spill folders", "[cli][stream][errors]") {
    const std::string input = small_scene("cli_stream_err");
    const std::string out = temp_path("cli_stream_err.svg");
    std::filesystem::remove(out);
    auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " --stream");
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("--stream: the streaming path does not write .svg (it draws every input point)") !=
          std::string::npos);
    const std::string edges = temp_path("cli_stream_err.edges");
    std::filesystem::remove(edges);
    for (const char* option : {"--mu 2x", "--theta auto", "--drop-chains", "--jump-ratio 6", "--tiles 1"}) {
        r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(edges) + " --stream " + option);
        INFO(option << ": " << r.output);
        CHECK(r.exit_code == 2);
    }
    // Over budget but not streamable: runs in memory and says why.
    const std::string big = temp_path("cli_stream_big");
    REQUIRE(run_peel("generate mixed --points 30000 --seed 5 -q -o " + shell_quoted(big)).exit_code == 0);
    r = run_peel("reconstruct " + shell_quoted(big + ".xy") + " -o " + shell_quoted(out) + " --memory 1");
    CHECK(r.exit_code == 0);
    CHECK(r.output.find("over the budget of 1 MiB, but the streaming path does not write .svg (it draws every "
                        "input point): running in memory") != std::string::npos);
    const std::string missing = temp_path("cli_no_such_spill_folder");
    r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(edges) + " --stream --tmp " +
                 shell_quoted(missing));
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("spill file in " + missing) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(edges));
}

TEST_CASE("the option --auto turns on every automatic mode, --plain clears them, later options win", "[cli]") {
    const std::string input = small_scene("cli_auto");
    const std::string plain = reconstruct_bytes(shell_quoted(input), temp_path("cli_auto_plain.edges"));
    CHECK(reconstruct_bytes(shell_quoted(input), temp_path("cli_auto_cleared.edges"),
                            "--mu 4x --theta 2 --drop-chains --jump-ratio 6 --plain") == plain);
    const std::string report = temp_path("cli_auto_report.json");
    reconstruct_bytes(shell_quoted(input), temp_path("cli_auto.edges"), "--auto --mu 4x --report " + shell_quoted(report));
    const std::string json = read_file(report);
    CHECK(json.find("\"mu\": \"4x\"") != std::string::npos);
    CHECK(json.find("\"theta\": \"auto\"") != std::string::npos);
    // --auto filters chains only where it detects outlier chains; --drop-chains after it filters every input.
    CHECK(json.find("\"drop-chains\": \"false\"") != std::string::npos);
    reconstruct_bytes(shell_quoted(input), temp_path("cli_auto_forced.edges"), "--auto --drop-chains --report " + shell_quoted(report));
    CHECK(read_file(report).find("\"drop-chains\": \"true\"") != std::string::npos);
    CHECK(reconstruct_bytes(shell_quoted(input), temp_path("cli_auto_same.edges"), "--auto --mu 4x") ==
          reconstruct_bytes(shell_quoted(input), temp_path("cli_auto_spelled.edges"), "--mu 4x --theta auto --drop-chains"));
}
