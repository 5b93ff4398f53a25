// Faults and extremes: extreme coordinates and sizes through the API, and
// broken, changing or unreadable inputs, full disks and killed runs through
// the peel command. Each ends in the exact result or a clear error.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "peel/generate/scenes.hpp"
#include "peel/io/error.hpp"
#include "peel/io/text_reader.hpp"
#include "peel/reconstruct.hpp"
#include "test_support.hpp"

extern char** environ;

using namespace peel;
using testing::scene;
namespace fs = std::filesystem;
using testing::read_file;
using testing::run_peel;
using testing::fresh_folder;
using testing::shell_quoted;
using testing::temp_path;
using testing::temporaries_in;
using testing::write_file;

namespace {

// Options that pick a path: tiles, threads, points per tile.
Options paths(unsigned tiles, unsigned threads, std::size_t tile_points) {
    Options o;
    set_tiles(o, tiles);
    o.threads = threads;
    o.tile_points = tile_points;
    return o;
}

// Requires valid invariants on the global path and the same result on the tiled path.
void require_tiled_equals_global(const std::vector<Point>& points) {
    const Reconstruction global = reconstruct(points, paths(1, 1, 8192));
    testing::verify_reconstruction(points, global);
    for (const Options& tiled : {paths(0, 1, 200), paths(0, 2, 2000), paths(0, 4, 8192)}) {
        const Reconstruction r = reconstruct(points, tiled);
        INFO(tiled.tile_points << " points a tile, " << tiled.threads << " threads, " << r.stats.tiling.tiles
                               << " tiles");
        testing::verify_reconstruction(points, r);
        REQUIRE(testing::same_result(global, r));
    }
}

// True when the filesystem of dir supports unnamed temporaries (O_TMPFILE).
bool supports_tmpfile(const std::string& dir) {
    const int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY, 0600);
    if (fd >= 0) ::close(fd);
    return fd >= 0;
}

// A tmpfs of the given size mounted at dir while it lives (needs root).
class SmallFilesystem {
public:
    SmallFilesystem(const std::string& dir, const std::string& size) : dir_(dir) {
        mounted_ = ::geteuid() == 0 && ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
    }
    ~SmallFilesystem() {
        if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
    }
    SmallFilesystem(const SmallFilesystem&) = delete;
    SmallFilesystem& operator=(const SmallFilesystem&) = delete;
    bool mounted() const { return mounted_; }

private:
    std::string dir_;
    bool mounted_ = false;
};

// Starts the peel binary with the arguments, output discarded; returns its pid.
pid_t spawn_peel(const std::vector<std::string>& arguments) {
    std::vector<std::string> args{PEEL_BINARY};
    args.insert(args.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    const int error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    REQUIRE(error == 0);
    return pid;
}

// True once process pid holds an open file of nonzero size in dir (its output being written).
bool writing_into(pid_t pid, const std::string& dir) {
    std::error_code ec;
    for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
        const std::string target = fs::read_symlink(fd.path(), ec).string();
        struct stat info {};
        if (!ec && target.rfind(dir + "/", 0) == 0 && ::stat(fd.path().c_str(), &info) == 0 && info.st_size > 0)
            return true;
    }
    return false;
}

// True when process pid has exited (reaped here); false while it runs.
bool exited(pid_t pid) {
    int status = 0;
    return ::waitpid(pid, &status, WNOHANG) == pid;
}

// Sets a file's modification time to the given age.
void make_old(const std::string& path, std::chrono::seconds age) {
    const auto when = fs::file_time_type::clock::now() - age;
    fs::last_write_time(path, when);
}

}  // namespace

// ---------------------------------------------------------------- extremes through the API

TEST_CASE("coordinates near +-1e300 keep the invariants and tiled equals global", "[faults][scale]") {
    std::vector<Point> points;
    for (const Point& p : scene("mixed", 3000, 21)) points.push_back({p.x * 1e297, p.y * -1e297});  // spans +-1e300
    require_tiled_equals_global(points);
    std::vector<Point> apart;  // two clusters near (1e300, 1e300) and (-1e300, -1e300): differences overflow
    for (const Point& p : scene("circles", 2000, 22)) {
        apart.push_back({1e300 + p.x * 1e286, 1e300 + p.y * 1e286});
        apart.push_back({-1e300 - p.x * 1e286, -1e300 - p.y * 1e286});
    }
    require_tiled_equals_global(apart);
}

TEST_CASE("points 1e-300 apart keep the invariants and tiled equals global", "[faults][scale]") {
    std::vector<Point> points;
    for (const Point& p : scene("lattice", 1000, 23)) points.push_back({p.x * 1e-300, p.y * 1e-300});
    require_tiled_equals_global(points);
    std::vector<Point> near_one;  // consecutive doubles near 1: the finest spacing there is
    for (int i = 0; i < 60; ++i)
        for (int j = 0; j < 60; ++j)
            near_one.push_back({std::nextafter(1.0, 2.0) + i * 2.220446049250313e-16, 1.0 + j * 2.220446049250313e-16});
    require_tiled_equals_global(near_one);
}

TEST_CASE("ten million copies of one point are one vertex and ten million minus one duplicates",
          "[faults][duplicates][large]") {
    const std::vector<Point> points(10'000'000, Point{1.5, -2.5});
    {
        const Reconstruction r = reconstruct(points);  // the tiled path hands this to the global path
        CHECK(r.stats.input.vertices == 1);
        CHECK(r.edges.empty());
        CHECK(r.curves.size() == 0);
        CHECK(r.isolated == std::vector<PointId>{0});
        REQUIRE(r.duplicates.size() == points.size() - 1);
        bool ascending_from_one = true;
        for (std::size_t i = 0; i < r.duplicates.size(); ++i) ascending_from_one &= r.duplicates[i] == i + 1;
        CHECK(ascending_from_one);
    }
}

// Regression: CGAL walks every edge to place a point in a 1-dimensional
// triangulation, so inserting collinear points in its spatial order took
// quadratic time (hours here); insert_distinct now inserts them along the line.
TEST_CASE("a million collinear points are one open path, without a quadratic 1-D insertion",
          "[faults][collinear][large]") {
    constexpr std::size_t n = 1'000'000;
    std::vector<Point> line(n);
    for (std::size_t i = 0; i < n; ++i) line[i] = {3.0 * double(i) + 1.0, 5.0 - 2.0 * double(i)};
    const auto points = testing::permuted(line, testing::permutation(n, 24));
    for (const Options& options : {Options{}, paths(1, 0, 8192)}) {
        const Reconstruction r = reconstruct(points, options);
        CHECK(r.edges.size() == n - 1);
        CHECK(r.isolated.empty());
        REQUIRE(r.curves.size() == 1);
        CHECK(r.curves.info[0].kind == CurveKind::open);
        const auto path = r.curves.vertices(0);
        REQUIRE(path.size() == n);
        bool in_order = true;  // from the lex-smaller end, x = 1, 4, 7, ...
        for (std::size_t k = 0; k < n; ++k) in_order &= points[path[k]].x == 3.0 * double(k) + 1.0;
        CHECK(in_order);
    }
}

TEST_CASE("one tile holding every point and all others empty", "[faults][cluster]") {
    std::vector<Point> points;  // a dense cluster in [0, 1]^2 and five points a million away
    for (const Point& p : scene("circles", 20000, 25)) points.push_back({0.5 + p.x * 1e-3, 0.5 + p.y * 1e-3});
    for (const Point& far : {Point{-1e6, -1e6}, Point{1e6, -1e6}, Point{1e6, 1e6}, Point{-1e6, 1e6}, Point{0, 1e6}})
        points.push_back(far);
    require_tiled_equals_global(points);
}

// ---------------------------------------------------------------- broken and changing inputs

TEST_CASE("a truncated file or a broken last line is an error naming file and line", "[faults][input]") {
    const std::string input = temp_path("faults_truncated.xy");
    const std::string out = temp_path("faults_truncated_out.edges");
    const std::pair<const char*, const char*> cases[] = {
        {"1 2\n3 4\n5 6\n7", "faults_truncated.xy:4: expected 2 coordinates, got 1"},
        {"1 2\n3 4\n5 6\n7 8.5e", "faults_truncated.xy:4: expected a number, got \"8.5e\""},
        {"1 2\n3 4\n5 6\n7 -", "faults_truncated.xy:4: expected a number, got \"-\""},
        {"1 2\r\n3 4\r\n5,", "faults_truncated.xy:3: expected a number, got \"\""},
    };
    for (const auto& [text, message] : cases) {
        write_file(input, text);
        fs::remove(out);
        const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out));
        INFO(text);
        CHECK(r.exit_code == 1);
        CHECK(r.output.find(message) != std::string::npos);
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("input from a pipe with a broken last line is an error naming the line", "[faults][input]") {
    const std::string out = temp_path("faults_pipe_out.edges");
    fs::remove(out);
    const std::string command = "printf '1 2\\n3 4\\n5' | '" + std::string(PEEL_BINARY) + "' reconstruct /dev/stdin -o " +
                                shell_quoted(out) + " 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    REQUIRE(pipe != nullptr);
    std::string output;
    char buffer[512];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) output.append(buffer, n);
    const int status = ::pclose(pipe);
    CHECK(WEXITSTATUS(status) == 1);
    CHECK(output.find("/dev/stdin:3: expected 2 coordinates, got 1") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
}

// Regression: the reader used to mmap the file, and a file truncated while it
// was parsed raised SIGBUS. It now read(2)s the file into memory: a read racing
// the truncation sees the old bytes, the truncated file, or (Linux zeroes the
// cut page before dropping it) old bytes then zeros; each parses cleanly or
// fails with an IoError naming the file.
TEST_CASE("a file truncated while it is read gives its points or a clear error, never a crash",
          "[faults][input]") {
    const std::string path = temp_path("faults_shrinking.xy");
    std::string text;
    for (int i = 0; i < 400000; ++i) text += std::to_string(1000000 + i) + " " + std::to_string(i) + ".25\n";
    const std::size_t cut = text.find('\n', text.size() / 2) + 3;  // "10" alone on the last line: not a point
    const auto broken_line = static_cast<std::size_t>(std::count(text.begin(), text.begin() + cut, '\n')) + 1;
    const std::vector<Point> whole = io::parse_text_points(text, "whole");
    SECTION("truncated before the read") {
        write_file(path, text);
        REQUIRE(::truncate(path.c_str(), static_cast<off_t>(cut)) == 0);
        CHECK_THROWS_WITH(io::read_text_points(path),
                          path + ":" + std::to_string(broken_line) + ": expected 2 coordinates, got 1");
    }
    SECTION("truncated during the read") {
        for (int round = 0; round < 24; ++round) {
            write_file(path, text);
            int truncated = -1;  // set by the thread, checked after join (Catch is not thread-safe)
            std::thread truncate([&] {
                std::this_thread::sleep_for(std::chrono::microseconds(150 * round));
                truncated = ::truncate(path.c_str(), static_cast<off_t>(cut));
            });
            try {
                const std::vector<Point> points = io::read_text_points(path);
                // Whole, or cut at a line end, or at a digit that still leaves a number.
                CHECK(points.size() <= whole.size());
                CHECK(points.size() >= broken_line - 1);
                CHECK((points.empty() || std::equal(points.begin(), points.end() - 1, whole.begin())));
            } catch (const io::IoError& e) {
                CHECK(e.file() == path);
                CHECK(e.line() >= broken_line);
            }
            truncate.join();
            CHECK(truncated == 0);
        }
    }
}

TEST_CASE("unreadable inputs exit with 1 and name the file", "[faults][input]") {
    const std::string out = temp_path("faults_unreadable_out.edges");
    const std::string folder = fresh_folder("faults_a_folder");
    const std::string plain = temp_path("faults_plain_file");
    write_file(plain, "1 2\n");
    const std::pair<std::string, std::string> cases[] = {
        {folder, "cannot open: Is a directory"},
        {plain + "/points.xy", "cannot open: Not a directory"},
        {temp_path("faults_missing.xy"), "cannot open: No such file or directory"},
    };
    for (const auto& [input, message] : cases) {
        fs::remove(out);
        const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out));
        INFO(input);
        CHECK(r.exit_code == 1);
        CHECK(r.output.find(input + ": " + message) != std::string::npos);
        CHECK_FALSE(fs::exists(out));
    }
}

// ---------------------------------------------------------------- outputs

TEST_CASE("a full disk is exit 1 naming the file, and leaves no partial or temporary file",
          "[faults][output]") {
    const std::string input = temp_path("faults_disk.xy");
    REQUIRE(run_peel("generate mixed --points 60000 --seed 26 -q -o " + shell_quoted(temp_path("faults_disk"))).exit_code == 0);
    const std::string dir = fresh_folder("faults_small_fs");
    const SmallFilesystem disk(dir, "1m");
    if (!disk.mounted()) {
        WARN("cannot mount a 1 MB tmpfs here (needs root and CAP_SYS_ADMIN): full disk not checked with a real "
             "filesystem (test_writers checks it with RLIMIT_FSIZE)");
        return;
    }
    // .obj and .ply are written while the curves are assembled (the edges are final first).
    for (const char* ext : {"geojson", "csv", "wkt", "svg", "obj", "ply"}) {
        const std::string out = dir + "/out." + ext;
        write_file(out, "old\n");
        const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out));
        INFO(ext << ": " << r.output);
        CHECK(r.exit_code == 1);
        CHECK(r.output.find(out + ": write failed: No space left on device") != std::string::npos);
        CHECK(read_file(out) == "old\n");
        CHECK(temporaries_in(dir).empty());
        CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 1);
        fs::remove(out);
    }
    // The streaming path's .ply (1.4 MB of records) fills it as it goes, and so does its .csv
    // (3.5 MB, written from the out-of-core curves); the spill folder is elsewhere and left empty.
    for (const char* ext : {"ply", "csv"}) {
        const std::string out = dir + "/out." + ext;
        const std::string spill = fresh_folder("faults_disk_spill");
        const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " --stream --tmp " +
                                shell_quoted(spill));
        INFO(ext << ": " << r.output);
        CHECK(r.exit_code == 1);
        CHECK(r.output.find(out + ": write failed: No space left on device") != std::string::npos);
        CHECK(fs::is_empty(dir));
        CHECK(fs::is_empty(spill));
    }
}

TEST_CASE("a full spill disk is exit 1 naming the spill folder, and leaves nothing behind", "[faults][stream]") {
    const std::string input = temp_path("faults_spill.xy");
    REQUIRE(run_peel("generate mixed --points 200000 --seed 28 -q -o " + shell_quoted(temp_path("faults_spill"))).exit_code == 0);
    const std::string dir = fresh_folder("faults_small_spill");
    const SmallFilesystem disk(dir, "1m");
    if (!disk.mounted()) {
        WARN("cannot mount a 1 MB tmpfs here (needs root and CAP_SYS_ADMIN): a full spill disk not checked");
        return;
    }
    for (const char* ext : {"edges", "csv"}) {
        const std::string out = temp_path(std::string("faults_spill_out.") + ext);
        fs::remove(out);
        const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " --stream --tmp " +
                                shell_quoted(dir));
        INFO(ext << ": " << r.output);
        CHECK(r.exit_code == 1);
        CHECK(r.output.find("spill file in " + dir + ": write failed") != std::string::npos);
        CHECK(r.output.find("No space left on device") != std::string::npos);
        CHECK_FALSE(fs::exists(out));
        CHECK(fs::is_empty(dir));
    }
}

TEST_CASE("a spill disk that holds the points but not the curves is exit 1, and leaves nothing behind",
          "[faults][stream]") {
    const std::string input = temp_path("faults_curve_spill.xy");
    REQUIRE(run_peel("generate mixed --points 60000 --seed 26 -q -o " + shell_quoted(temp_path("faults_curve_spill")))
                .exit_code == 0);
    const std::string dir = fresh_folder("faults_curve_spill_fs");
    const SmallFilesystem disk(dir, "3m");  // the points' spill is 1.5 MB, the curves' 2.8 MB more
    if (!disk.mounted()) {
        WARN("cannot mount a 3 MB tmpfs here (needs root and CAP_SYS_ADMIN): a full curve spill not checked");
        return;
    }
    const std::string edges = temp_path("faults_curve_spill_out.edges"), csv = temp_path("faults_curve_spill_out.csv");
    fs::remove(edges);
    fs::remove(csv);
    CHECK(run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(edges) + " -q --stream --tmp " +
                   shell_quoted(dir)).exit_code == 0);
    const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(csv) + " --stream --tmp " +
                            shell_quoted(dir));
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("spill file in " + dir + ": write failed") != std::string::npos);
    CHECK_FALSE(fs::exists(csv));
    CHECK(fs::is_empty(dir));
}

TEST_CASE("a run killed with SIGKILL leaves no output file", "[faults][output][kill]") {
    const std::string input = temp_path("faults_kill.xy");
    static const bool generated =  // once for both sections
        run_peel("generate mixed --points 1000000 --seed 27 -q -o " + shell_quoted(temp_path("faults_kill"))).exit_code == 0;
    REQUIRE(generated);
    const std::string dir = fs::canonical(fresh_folder("faults_kill_out")).string();
    const std::string out = dir + "/out.geojson";
    SECTION("while it reads and computes") {
        const pid_t pid = spawn_peel({"reconstruct", input, "-o", out});
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        REQUIRE_FALSE(exited(pid));
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
        CHECK_FALSE(fs::exists(out));
        CHECK(temporaries_in(dir).empty());
    }
    SECTION("while it writes the output") {
        const pid_t pid = spawn_peel({"reconstruct", input, "-o", out});
        bool caught = false;
        while (!caught && !exited(pid)) {
            caught = writing_into(pid, dir);
            if (!caught) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        REQUIRE(caught);  // the 45 MB write outlasts many polls
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
        CHECK_FALSE(fs::exists(out));
        if (supports_tmpfile(dir)) {
            CHECK(temporaries_in(dir).empty());  // the unnamed temporary died with the process
        } else {
            // mkstemp fallback: the temporary stays, named after its target, for a later run to clear.
            const auto left = temporaries_in(dir);
            REQUIRE(left.size() == 1);
            CHECK(left[0].rfind("out.geojson.peel-tmp-", 0) == 0);
        }
    }
}

TEST_CASE("a commit removes its target's temporaries left an hour ago, and nothing else", "[faults][output]") {
    const std::string dir = fresh_folder("faults_stale");
    const std::string input = temp_path("faults_stale.xy");
    write_file(input, "0 0\n1 0\n0 1\n");
    const std::string out = dir + "/out.edges";
    const std::string stale = out + ".peel-tmp-Ab3xYz";
    for (const std::string& name : {stale, out + ".peel-tmp-Fresh1", dir + "/other.edges.peel-tmp-Old999",
                                    out + ".peel-tmp-TooLong7", out + ".peel-tmp-Short"})
        write_file(name, "left over\n");
    for (const std::string& name : {stale, dir + "/other.edges.peel-tmp-Old999", out + ".peel-tmp-TooLong7",
                                    out + ".peel-tmp-Short"})
        make_old(name, std::chrono::hours(2));
    REQUIRE(run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " -q").exit_code == 0);
    CHECK(read_file(out) == "0 1\n0 2\n");  // Step 1 drops the hypotenuse
    CHECK_FALSE(fs::exists(stale));
    CHECK(fs::exists(out + ".peel-tmp-Fresh1"));  // may belong to a run still writing
    CHECK(fs::exists(dir + "/other.edges.peel-tmp-Old999"));
    CHECK(fs::exists(out + ".peel-tmp-TooLong7"));
    CHECK(fs::exists(out + ".peel-tmp-Short"));
}
