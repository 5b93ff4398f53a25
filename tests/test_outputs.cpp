// The peel command's inputs and outputs as a shell user meets them: "-" for
// standard input and output, symlinks, FIFOs and devices written through,
// outputs that would destroy an input refused.
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "binary_fixtures.hpp"
#include "peel/io/gis.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using peel::testing::read_file;
using peel::testing::run_peel;
using peel::testing::shell_quoted;
using peel::testing::temp_path;
using peel::testing::write_file;

namespace {

// The formats each path writes; the streaming path writes all but .svg.
const char* const kFormats[] = {"edges", "geojson", "wkt", "csv", "svg", "geojsonl", "obj", "ply"};

// Runs a shell command line whose own redirections say where everything goes; its exit code.
int run_shell(const std::string& command) {
    const int status = std::system(("timeout 120 " + command).c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The peel binary, quoted for the shell.
std::string peel_command() { return shell_quoted(PEEL_BINARY); }

// A small scene with outliers and nesting; returns the .xy path.
std::string scene(const std::string& name) {
    const std::string prefix = temp_path(name);
    REQUIRE(run_peel("generate mixed --points 3000 --seed 5 --outliers 0.1 -q -o " + shell_quoted(prefix)).exit_code == 0);
    return prefix + ".xy";
}

// The bytes peel writes to a regular file for the inputs (shell-quoted) in format.
std::string file_bytes(const std::string& inputs, const std::string& format) {
    const std::string out = temp_path("outputs_reference." + format);
    fs::remove(out);
    const auto r = run_peel("reconstruct " + inputs + " -o " + shell_quoted(out) + " -q");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    return read_file(out);
}

// The reconstruct options among batch options (the ones about jobs dropped).
std::string options_for_reconstruct(const std::string& batch_options) {
    std::string kept;
    std::istringstream words(batch_options);
    for (std::string w; words >> w;) {
        if (w == "--jobs") {
            words >> w;
            continue;
        }
        kept += " " + w;
    }
    return kept;
}

}  // namespace

// Regression: "-o - --format geojson" created a file named "-" and said "wrote -".
TEST_CASE("output - writes the file's bytes to standard output and the summary to stderr", "[cli][outputs]") {
    const std::string input = scene("outputs_stdout");
    const std::string got = temp_path("outputs_stdout.got"), err = temp_path("outputs_stdout.err");
    for (const char* format : kFormats) {
        INFO(format);
        const std::string cmd = peel_command() + " reconstruct " + shell_quoted(input) + " -o - --format " + format;
        REQUIRE(run_shell(cmd + " > " + shell_quoted(got) + " 2> " + shell_quoted(err)) == 0);
        CHECK(read_file(got) == file_bytes(shell_quoted(input), format));
        CHECK(read_file(err).find("peel: wrote standard output") != std::string::npos);
        if (std::string(format) == "svg") continue;
        REQUIRE(run_shell(cmd + " --stream -q | cat > " + shell_quoted(got)) == 0);
        CHECK(read_file(got) == file_bytes(shell_quoted(input), format));
    }
    CHECK_FALSE(fs::exists("-"));
    const auto no_format = run_peel("reconstruct " + shell_quoted(input) + " -o -");
    CHECK(no_format.exit_code == 2);
    CHECK(no_format.output.find("-o - writes to standard output; name its format with --format") != std::string::npos);
}

// Regression: "-o /dev/stdout" as root replaced the /dev/stdout symlink with a regular file.
TEST_CASE("outputs /dev/stdout and /dev/null are written through and stay what they are", "[cli][outputs]") {
    const std::string input = scene("outputs_devices");
    const std::string got = temp_path("outputs_devices.got");
    const bool stdout_was_link = fs::is_symlink("/dev/stdout");
    for (const char* format : {"edges", "ply", "geojson"}) {
        REQUIRE(run_shell(peel_command() + " reconstruct " + shell_quoted(input) + " -q -o /dev/stdout --format " + format +
                          " | cat > " + shell_quoted(got)) == 0);
        CHECK(read_file(got) == file_bytes(shell_quoted(input), format));
        REQUIRE(run_peel("reconstruct " + shell_quoted(input) + " -q -o /dev/null --format " + format).exit_code == 0);
        REQUIRE(run_peel("reconstruct " + shell_quoted(input) + " -q --stream -o /dev/null --format " + format).exit_code == 0);
    }
    CHECK(fs::is_symlink("/dev/stdout") == stdout_was_link);
    CHECK(fs::is_character_file("/dev/null"));
}

// Regression: a FIFO output was replaced by a regular file and its reader got 0 bytes.
TEST_CASE("a FIFO output is written through: its reader gets every byte, the PLY header too", "[cli][outputs]") {
    const std::string input = scene("outputs_fifo");
    const std::string fifo = temp_path("outputs.fifo"), got = temp_path("outputs_fifo.got");
    fs::remove(fifo);
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    for (const char* format : {"edges", "ply", "csv"}) {
        for (const char* options : {"", "--stream"}) {
            INFO(format << " " << options);
            fs::remove(got);
            // The reader starts first; a check that opened and closed the FIFO would end it with 0 bytes.
            const std::string cmd = "sh -c 'cat " + fifo + " > " + got + " & " + PEEL_BINARY + " reconstruct " + input +
                                    " -q -o " + fifo + " --format " + format + " " + options + "; rc=$?; wait; exit $rc'";
            REQUIRE(run_shell(cmd) == 0);
            CHECK(read_file(got) == file_bytes(shell_quoted(input), format));
            CHECK(fs::is_fifo(fifo));
        }
    }
}

// Regression: a symlink output was replaced by a file and the file it pointed to left as it was.
TEST_CASE("a symlink output writes its target and the link stays", "[cli][outputs]") {
    const std::string input = scene("outputs_link");
    const std::string target = temp_path("outputs_link_target.geojson"), link = temp_path("outputs_link.geojson");
    write_file(target, "old\n");
    fs::remove(link);
    fs::create_symlink(target, link);
    REQUIRE(run_peel("reconstruct " + shell_quoted(input) + " -q -o " + shell_quoted(link)).exit_code == 0);
    CHECK(fs::is_symlink(link));
    CHECK(read_file(target) == file_bytes(shell_quoted(input), "geojson"));
    REQUIRE(run_peel("reconstruct " + shell_quoted(input) + " -q --stream -o " + shell_quoted(link)).exit_code == 0);
    CHECK(fs::is_symlink(link));
    CHECK(read_file(target) == file_bytes(shell_quoted(input), "geojson"));
}

// Regression: "-o same.xy --format wkt" overwrote its own input.
TEST_CASE("an output that is an input, or another output, is refused before anything is read", "[cli][outputs][errors]") {
    const std::string input = scene("outputs_clobber");
    const std::string before = read_file(input);
    const std::string link = temp_path("outputs_clobber_link.wkt");
    fs::remove(link);
    fs::create_symlink(input, link);
    const std::string second = temp_path("outputs_clobber_second.xy");
    write_file(second, "1 2\n3 4\n5 7\n");
    for (const std::string& out : {input, link}) {
        for (const char* options : {"", "--stream", "--tiles 1"}) {
            const auto r = run_peel("reconstruct " + shell_quoted(second) + " " + shell_quoted(input) + " -o " +
                                    shell_quoted(out) + " --format wkt " + options);
            CHECK(r.exit_code == 2);
            CHECK(r.output.find("is the input " + input) != std::string::npos);
        }
    }
    const auto report = run_peel("reconstruct " + shell_quoted(second) + " -o " + shell_quoted(temp_path("o.edges")) +
                                 " --report " + shell_quoted(second));
    CHECK(report.exit_code == 2);
    const std::string out = temp_path("outputs_clobber_out.edges");
    fs::remove(out);
    const auto twice = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " --report " +
                                shell_quoted(out));
    CHECK(twice.exit_code == 2);
    CHECK(twice.output.find("are one file") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    const auto simplify = run_peel("simplify " + shell_quoted(input) + " --mu 2 -o " + shell_quoted(link));
    CHECK(simplify.exit_code == 2);
    CHECK(read_file(input) == before);
    CHECK(fs::is_symlink(link));
    CHECK(run_shell(peel_command() + " reconstruct - -q -o - --format edges < " + shell_quoted(input) + " >> " +
                    shell_quoted(input) + " 2>/dev/null") == 2);
    CHECK(read_file(input) == before);
}

// Regression: "-" as input was "cannot open".
TEST_CASE("input - reads standard input in every format, from a pipe or a file, on both paths", "[cli][outputs][readers]") {
    const std::string input = scene("outputs_stdin");
    const std::string npy_prefix = temp_path("outputs_stdin_npy");
    REQUIRE(run_peel("generate mixed --points 3000 --seed 5 --outliers 0.1 -q --npy -o " + shell_quoted(npy_prefix)).exit_code == 0);
    const std::string ply = temp_path("outputs_stdin.ply");
    REQUIRE(run_peel("reconstruct " + shell_quoted(input) + " -q -o " + shell_quoted(ply)).exit_code == 0);
    peel::testing::LasSpec spec;
    spec.xs = {0, 4, 4, 0, 2};
    spec.ys = {0, 0, 3, 3, 1};
    const std::string las = temp_path("outputs_stdin.las");
    write_file(las, peel::testing::las_file(spec));
    const std::string got = temp_path("outputs_stdin.edges");
    for (const std::string& file : {input, npy_prefix + ".npy", ply, las}) {
        const std::string expected = file_bytes(shell_quoted(file), "edges");
        for (const char* options : {"", "--stream --tmp " PEEL_TEST_TMP, "--tiles 1"}) {
            INFO(file << " " << options);
            fs::remove(got);
            REQUIRE(run_shell("cat " + shell_quoted(file) + " | " + peel_command() + " reconstruct - -q -o " + shell_quoted(got) +
                              " " + options) == 0);
            CHECK(read_file(got) == expected);
            fs::remove(got);
            REQUIRE(run_shell(peel_command() + " reconstruct - -q -o " + shell_quoted(got) + " " + options + " < " +
                              shell_quoted(file)) == 0);
            CHECK(read_file(got) == expected);
        }
    }
    const std::string first = temp_path("outputs_stdin_first.xy");
    write_file(first, "100 100\n101 100\n");
    REQUIRE(run_shell(peel_command() + " reconstruct " + shell_quoted(first) + " - -q -o " + shell_quoted(got) + " < " +
                      shell_quoted(input)) == 0);
    CHECK(read_file(got) == file_bytes(shell_quoted(first) + " " + shell_quoted(input), "edges"));
}

TEST_CASE("standard input: bad lines are named <stdin>:N, and - is read once", "[cli][outputs][errors]") {
    const std::string out = temp_path("outputs_stdin_bad.edges");
    fs::remove(out);
    const std::string err = temp_path("outputs_stdin_bad.err");
    for (const char* options : {"", "--stream"}) {
        CHECK(run_shell("printf '1 2\\n3 4\\nfoo 5\\n' | " + peel_command() + " reconstruct - -o " + shell_quoted(out) + " " +
                        options + " 2> " + shell_quoted(err)) == 1);
        CHECK(read_file(err).find("<stdin>:3: expected a number, got \"foo\"") != std::string::npos);
        CHECK_FALSE(fs::exists(out));
    }
    const auto twice = run_peel("reconstruct - - -o " + shell_quoted(out) + " < /dev/null");
    CHECK(twice.exit_code == 2);
    CHECK(twice.output.find("standard input (-) can be read once") != std::string::npos);
}

// Regression: a text file holding only "hello world" gave "0 points", exit 0.
TEST_CASE("a text input with no point line is an error naming the file and its first line", "[cli][errors]") {
    const std::string bad = temp_path("outputs_hello.xy"), out = temp_path("outputs_hello.edges");
    fs::remove(out);
    for (const char* options : {"", "--stream"}) {
        write_file(bad, "hello world\n");
        auto r = run_peel("reconstruct " + shell_quoted(bad) + " -o " + shell_quoted(out) + " " + options);
        CHECK(r.exit_code == 1);
        CHECK(r.output.find("outputs_hello.xy:1: expected a number, got \"hello\"") != std::string::npos);
        write_file(bad, "\n# exported\nX,Y\n");
        r = run_peel("reconstruct " + shell_quoted(bad) + " -o " + shell_quoted(out) + " " + options);
        CHECK(r.exit_code == 1);
        CHECK(r.output.find("outputs_hello.xy:3: no points: the header \"X,Y\" has no point line after it") !=
              std::string::npos);
        CHECK_FALSE(fs::exists(out));
    }
}

namespace {

// The "Feature Count" lines ogrinfo prints for every layer of a GIS file, or "" when it cannot open it.
std::string ogr_feature_counts(const std::string& path) {
    const std::string counts = temp_path("outputs_gis.counts");
    run_shell("ogrinfo -so -al " + shell_quoted(path) + " 2>/dev/null | grep 'Feature Count' > " + shell_quoted(counts));
    return read_file(counts);
}

// True when this peel writes GIS formats and ogrinfo is there to read them.
bool gis_testable() {
    if (!peel::io::gdal_available()) {
        WARN("peel built without GDAL: GIS outputs not tested");
        return false;
    }
    if (run_shell("ogrinfo --version > /dev/null 2>&1") != 0) {
        WARN("no ogrinfo: GIS outputs not tested");
        return false;
    }
    return true;
}

}  // namespace

// Regression guard for the GIS outputs: GDAL writes a scratch copy, which AtomicFile puts in place.
TEST_CASE("GIS outputs: a symlink's target is written, a FIFO gets the whole file, a failure leaves nothing", "[cli][outputs][gis]") {
    if (!gis_testable()) return;
    const std::string input = scene("outputs_gis");
    const std::string reference = temp_path("outputs_gis_reference.gpkg");
    REQUIRE(run_peel("reconstruct " + shell_quoted(input) + " -q -o " + shell_quoted(reference)).exit_code == 0);
    const std::string counts = ogr_feature_counts(reference);
    REQUIRE(std::count(counts.begin(), counts.end(), '\n') == 3);  // polygons, open curves, isolated points

    const std::string target = temp_path("outputs_gis_target.gpkg"), link = temp_path("outputs_gis_link.gpkg");
    write_file(target, "old\n");
    fs::remove(link);
    fs::create_symlink(target, link);
    for (const char* options : {"", "--stream"}) {
        REQUIRE(run_peel("reconstruct " + shell_quoted(input) + " -q -o " + shell_quoted(link) + " " + options).exit_code == 0);
        CHECK(fs::is_symlink(link));
        CHECK(ogr_feature_counts(target) == counts);
    }

    const std::string fifo = temp_path("outputs_gis.fifo"), got = temp_path("outputs_gis_fifo.gpkg");
    fs::remove(fifo);
    fs::remove(got);
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    REQUIRE(run_shell("sh -c 'cat " + fifo + " > " + got + " & " + PEEL_BINARY + " reconstruct " + input + " -q -o " +
                      fifo + " --format gpkg; rc=$?; wait; exit $rc'") == 0);
    CHECK(fs::is_fifo(fifo));
    CHECK(ogr_feature_counts(got) == counts);

    const std::string bad = temp_path("outputs_gis_bad.xy"), out = temp_path("outputs_gis_bad.gpkg");
    const std::string scratch = temp_path("outputs_gis_scratch");
    write_file(bad, read_file(input) + "1 oops\n");
    fs::remove(out);
    fs::remove_all(scratch);
    fs::create_directories(scratch);
    for (const char* format : {"gpkg", "shp", "fgb"}) {
        const auto r = run_peel("reconstruct " + shell_quoted(bad) + " -q --tmp " + shell_quoted(scratch) + " -o " +
                                shell_quoted(out) + " --format " + format);
        CHECK(r.exit_code == 1);
        CHECK_FALSE(fs::exists(out));
    }
    CHECK(fs::is_empty(scratch));
}

TEST_CASE("GIS outputs: a bad --crs, an unknown driver and a Shapefile to standard output are usage errors", "[cli][outputs][gis][errors]") {
    if (!gis_testable()) return;
    const std::string input = scene("outputs_gis_errors");
    const std::string out = temp_path("outputs_gis_errors.gpkg");
    fs::remove(out);
    const auto crs = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " --crs EPSG:99999999");
    CHECK(crs.exit_code == 2);
    CHECK(crs.output.find("--crs: GDAL cannot read \"EPSG:99999999\"") != std::string::npos);
    const auto driver = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " --format ogr:Nope");
    CHECK(driver.exit_code == 2);
    CHECK(driver.output.find("GDAL has no driver \"Nope\"") != std::string::npos);
    const auto shapefile = run_peel("reconstruct " + shell_quoted(input) + " -o - --format shp");
    CHECK(shapefile.exit_code == 2);
    CHECK(shapefile.output.find("a Shapefile is several files") != std::string::npos);
    const std::string geojson = temp_path("outputs_gis_errors.geojson");
    const auto unnamed = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(geojson) +
                                  " --crs '+proj=merc +ellps=GRS80'");
    CHECK(unnamed.exit_code == 2);
    CHECK(unnamed.output.find("GeoJSON names a CRS by authority and code") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    const std::string csv = temp_path("outputs_gis_errors.csv");
    const auto warned = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(csv) + " --crs EPSG:4326");
    CHECK(warned.exit_code == 0);
    CHECK(warned.output.find("warning: .csv carries no CRS") != std::string::npos);
}

// `peel batch` writes what `peel reconstruct` writes for each input, goes on past a bad one, and resumes.
TEST_CASE("batch: every output is reconstruct's, a bad input fails alone, --skip-existing resumes", "[cli][batch]") {
    const std::string dir = temp_path("batch"), out = dir + "/out", report = dir + "/report.json";
    fs::remove_all(dir);
    fs::create_directories(dir + "/in");
    std::string inputs;
    for (int seed = 1; seed <= 5; ++seed) {
        const std::string prefix = dir + "/in/scene" + std::to_string(seed);
        REQUIRE(run_peel("generate mixed --points 4000 --outliers 0.1 -q --seed " + std::to_string(seed) + " -o " +
                         shell_quoted(prefix)).exit_code == 0);
        inputs += " " + shell_quoted(prefix + ".xy");
    }
    write_file(dir + "/in/broken.xy", "1 2\n3 x\n");
    for (const char* options : {"", "--mu auto --jobs 2", "--drop-chains --jobs 1 --threads 2"}) {
        INFO(options);
        fs::remove_all(out);
        const auto r = run_peel("batch" + inputs + " " + shell_quoted(dir + "/in/broken.xy") + " --out-dir " +
                                shell_quoted(out) + " --format geojson --report " + shell_quoted(report) + " " + options);
        CHECK(r.exit_code == 1);
        CHECK(r.output.find("broken.xy:2: expected a number") != std::string::npos);
        CHECK(r.output.find("6 inputs, 5 written, 0 skipped, 1 failed") != std::string::npos);
        CHECK_FALSE(fs::exists(out + "/broken.geojson"));
        for (int seed = 1; seed <= 5; ++seed) {
            const std::string input = dir + "/in/scene" + std::to_string(seed) + ".xy";
            CHECK(read_file(out + "/scene" + std::to_string(seed) + ".geojson") ==
                  file_bytes(shell_quoted(input) + " " + options_for_reconstruct(options), "geojson"));
        }
        const std::string json = read_file(report);
        CHECK(json.find("\"failed\": 1") != std::string::npos);
        CHECK(json.find("\"status\": \"failed\", \"message\": ") != std::string::npos);
    }
    const std::string before = read_file(out + "/scene1.geojson");
    write_file(out + "/scene2.geojson", "kept\n");
    const auto resumed = run_peel("batch" + inputs + " --out-dir " + shell_quoted(out) + " --format geojson --skip-existing");
    CHECK(resumed.exit_code == 0);
    CHECK(resumed.output.find("5 inputs, 0 written, 5 skipped, 0 failed") != std::string::npos);
    CHECK(read_file(out + "/scene2.geojson") == "kept\n");
    CHECK(read_file(out + "/scene1.geojson") == before);
}

TEST_CASE("batch: two inputs of one name, standard input and a missing --format are usage errors", "[cli][batch][errors]") {
    const std::string dir = temp_path("batch_errors");
    fs::remove_all(dir);
    fs::create_directories(dir + "/a");
    fs::create_directories(dir + "/b");
    write_file(dir + "/a/x.xy", "0 0\n1 0\n0 1\n");
    write_file(dir + "/b/x.xy", "0 0\n1 0\n0 1\n");
    const auto clash = run_peel("batch " + shell_quoted(dir + "/a/x.xy") + " " + shell_quoted(dir + "/b/x.xy") +
                                " --out-dir " + shell_quoted(dir + "/out") + " --format edges");
    CHECK(clash.exit_code == 2);
    CHECK(clash.output.find("would both write x.edges") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/out"));
    CHECK(run_peel("batch - --out-dir " + shell_quoted(dir + "/out") + " --format edges").exit_code == 2);
    CHECK(run_peel("batch " + shell_quoted(dir + "/a/x.xy") + " --out-dir " + shell_quoted(dir + "/out")).exit_code == 2);
    CHECK(run_peel("batch " + shell_quoted(dir + "/a/x.xy") + " --format edges").exit_code == 2);
    CHECK(run_peel("batch " + shell_quoted(dir + "/a/x.xy") + " --out-dir " + shell_quoted(dir + "/out") +
                   " --format edges -o y.edges").exit_code == 2);
}
