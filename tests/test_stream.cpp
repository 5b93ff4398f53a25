// The streaming path writes the in-memory path's edges, edge for edge, on the hard cases.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <catch2/catch.hpp>

#include "engine/geometry/orientation.hpp"
#include "engine/stream/curve_pieces.hpp"
#include "engine/stream/spill.hpp"
#include "engine/triangulate/hull.hpp"
#include "peel/generate/scenes.hpp"
#include "peel/io/writers.hpp"
#include "peel/reconstruct.hpp"
#include "peel/stream.hpp"
#include "test_support.hpp"

using namespace peel;
using namespace peel::detail;  // the engine internals under test
using testing::scene;
namespace fs = std::filesystem;

namespace {

// A scan over points in chunks of the given size.
PointScan scan_of(const std::vector<Point>& points, std::size_t chunk) {
    return [&points, chunk](const std::function<void(std::span<const Point>)>& visit) {
        const std::span<const Point> all(points);
        for (std::size_t at = 0; at < all.size(); at += chunk) visit(all.subspan(at, std::min(chunk, all.size() - at)));
    };
}

// An empty folder for spill files.
std::string spill_folder() {
    const std::string dir = testing::temp_path("stream_spill_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// The edges and stats of a streaming run.
std::pair<std::vector<Edge>, StreamStats> streamed(const std::vector<Point>& points, std::size_t block_points,
                                                   unsigned threads, std::size_t chunk = 1777) {
    StreamOptions options;
    options.block_points = block_points;
    options.threads = threads;
    options.tile_points = 1000;
    options.tmp_dir = spill_folder();
    std::vector<Edge> edges;
    const StreamStats stats = reconstruct_streaming(scan_of(points, chunk), options, [&](std::span<const Edge> batch) {
        REQUIRE((edges.empty() || batch.empty() || edges.back() < batch.front()));
        edges.insert(edges.end(), batch.begin(), batch.end());
    });
    CHECK(fs::is_empty(options.tmp_dir));  // unnamed spill files: nothing is left behind
    return {edges, stats};
}

// The bytes of a file.
std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The curve formats a streaming run writes.
constexpr std::array kCurveFormats{io::Format::csv, io::Format::geojsonl, io::Format::geojson, io::Format::wkt};

// The bytes of each curve format written by the in-memory path.
std::vector<std::string> memory_curve_files(const std::vector<Point>& points, const Reconstruction& memory) {
    const std::string path = testing::temp_path("stream_memory_curves_" + std::to_string(::getpid()));
    std::vector<std::string> files;
    for (io::Format f : kCurveFormats) {
        io::write_result(path, f, points, memory);
        files.push_back(file_bytes(path));
    }
    fs::remove(path);
    return files;
}

// Requires the curve files of a streaming run to be those of the in-memory path, byte for byte.
void require_streamed_curves_equal(const std::vector<Point>& points, const Reconstruction& memory,
                                   const std::vector<std::string>& expected, std::size_t block_points, unsigned threads) {
    StreamOptions options;
    options.block_points = block_points;
    options.threads = threads;
    options.tile_points = 1000;
    options.tmp_dir = spill_folder();
    const std::string path = testing::temp_path("stream_curves_" + std::to_string(::getpid()));
    std::vector<std::string> got;
    const StreamStats stats = reconstruct_streaming_curves(scan_of(points, 1777), options, [&](const StreamedCurves& curves) {
        CHECK(curves.size() == memory.curves.size());
        CHECK(curves.isolated() == memory.isolated.size());
        for (io::Format f : kCurveFormats) {
            io::write_streamed_curves(path, f, curves);
            got.push_back(file_bytes(path));
        }
    });
    fs::remove(path);
    CHECK(fs::is_empty(options.tmp_dir));
    INFO("curves: " << stats.closed_curves << " closed (" << stats.holes << " holes), " << stats.open_curves
                    << " open, " << stats.isolated_points << " isolated");
    CHECK(stats.output_edges == memory.edges.size());
    CHECK(stats.closed_curves == memory.stats.curves.closed);
    CHECK(stats.holes == memory.stats.curves.holes);
    for (std::size_t k = 0; k < kCurveFormats.size(); ++k) {
        INFO(io::format_name(kCurveFormats[k]));
        REQUIRE(got[k] == expected[k]);
    }
}

// Requires the streaming edges, and the streaming curve files, to equal the
// in-memory ones at each block size and thread count.
void require_streaming_equals_memory(const std::vector<Point>& points, std::initializer_list<std::size_t> block_sizes,
                                     std::initializer_list<unsigned> thread_counts = {1, 2}) {
    const Reconstruction memory = reconstruct(points);
    const std::vector<std::string> curve_files = memory_curve_files(points, memory);
    for (std::size_t block_points : block_sizes) {
        for (unsigned threads : thread_counts) {
            const auto [edges, stats] = streamed(points, block_points, threads);
            INFO(points.size() << " points, " << block_points << " points a block, " << threads << " threads, "
                               << stats.blocks << " blocks, " << stats.regrown << " regrown windows");
            REQUIRE(edges == memory.edges);
            require_streamed_curves_equal(points, memory, curve_files, block_points, threads);
            CHECK(stats.points == points.size());
            CHECK(stats.output_edges == memory.edges.size());
            CHECK(stats.duplicates == memory.stats.input.duplicates);
            CHECK(stats.vertices == memory.stats.input.vertices);
        }
    }
}

}  // namespace

TEST_CASE("streaming equals in memory on every scene kind", "[stream]") {
    for (auto kind : generate::scene_kinds()) {
        INFO(kind);
        require_streaming_equals_memory(scene(kind.data(), 20000, 5), {600, 5000}, {2});
    }
}

TEST_CASE("streaming equals in memory with outliers, noise and far outliers", "[stream][outliers]") {
    for (double outliers : {0.2, 0.6}) require_streaming_equals_memory(scene("mixed", 20000, 6, 0.0, outliers), {700, 6000});
    require_streaming_equals_memory(scene("mixed", 20000, 7, 2.0, 0.05), {900});
    require_streaming_equals_memory(scene("mixed", 5000, 10, 0.0, 0.9), {300, 2000});
    auto points = scene("circles", 10000, 9);
    for (const Point& far : {Point{-1e5, 3e4}, Point{2e5, -7e4}, Point{5e2, 9e5}}) points.push_back(far);
    require_streaming_equals_memory(points, {500, 3000});
}

TEST_CASE("streaming equals in memory for a dense cluster inside a sparse field", "[stream][cluster]") {
    auto points = scene("mixed", 4000, 11, 0.0, 0.95);
    for (const Point& p : scene("circles", 20000, 12)) points.push_back({500 + p.x * 1e-3, 500 + p.y * 1e-3});
    require_streaming_equals_memory(points, {400, 5000});
}

TEST_CASE("streaming equals in memory on shuffled lattices and collinear runs", "[stream][lattice]") {
    std::vector<Point> lattice;
    for (int x = 0; x <= 100; ++x)
        for (int y = 0; y <= 100; ++y) lattice.push_back({double(x), double(y)});
    require_streaming_equals_memory(testing::permuted(lattice, testing::permutation(lattice.size(), 3)), {300, 3000});
    std::vector<Point> runs = scene("arcs", 6000, 13);
    double lo = INFINITY, hi = -INFINITY;
    for (const Point& p : runs) {
        lo = std::min(lo, p.x);
        hi = std::max(hi, p.x);
    }
    for (int line = 0; line <= 8; ++line)
        for (int k = 0; k < 300; ++k) runs.push_back({lo + (hi - lo) * line / 8.0, lo + (hi - lo) * k / 300.0});
    require_streaming_equals_memory(runs, {400, 2000});
}

TEST_CASE("streaming equals in memory on shuffled input", "[stream][order]") {
    const auto points = scene("mixed", 15000, 18, 0.0, 0.1);
    require_streaming_equals_memory(testing::permuted(points, testing::permutation(points.size(), 19)), {800}, {1, 2});
}

TEST_CASE("streaming equals in memory with duplicates, empty blocks and degenerate input", "[stream][degenerate]") {
    auto points = scene("nested", 8000, 14);
    const std::size_t n = points.size();
    for (std::size_t i = 0; i < n; i += 5) points.push_back(points[i]);
    require_streaming_equals_memory(points, {500, 3000});
    std::vector<Point> two;
    for (const Point& p : scene("circles", 3000, 15)) {
        two.push_back(p);
        two.push_back({p.x + 1e5, p.y + 1e5});
    }
    require_streaming_equals_memory(two, {400});
    for (std::size_t k : {0, 1, 2, 3, 4, 7}) require_streaming_equals_memory(scene("mixed", k, 16), {1, 300}, {1});
    std::vector<Point> collinear;
    for (int i = 0; i < 500; ++i) collinear.push_back({i * 0.5, i * 0.25});
    require_streaming_equals_memory(collinear, {50});
    CHECK(streamed(collinear, 50, 1).second.fell_back);
}

TEST_CASE("streaming equals in memory for tiny and huge coordinates", "[stream][scale]") {
    const auto base = scene("mixed", 6000, 17, 0.0, 0.1);
    for (double s : {1e-150, 1e150, 1e-300, 1e300}) {
        std::vector<Point> scaled;
        for (const Point& p : base) scaled.push_back({p.x * s, p.y * s});
        INFO("scale " << s);
        require_streaming_equals_memory(scaled, {700}, {2});
    }
}

TEST_CASE("streaming errors name the spill folder and leave nothing behind", "[stream][errors]") {
    const auto points = scene("mixed", 3000, 20);
    StreamOptions options;
    options.block_points = 500;
    options.tmp_dir = testing::temp_path("no/such/folder");
    const auto sink = [](std::span<const Edge>) {};
    REQUIRE_THROWS_WITH(reconstruct_streaming(scan_of(points, 1000), options, sink),
                        Catch::Contains("spill file in " + options.tmp_dir));
    // A scan that fails in its second pass: the error passes through, the folder stays empty.
    options.tmp_dir = spill_folder();
    int passes = 0;
    const PointScan failing = [&](const std::function<void(std::span<const Point>)>& visit) {
        ++passes;
        visit(std::span<const Point>(points).first(1000));
        if (passes == 2) throw std::runtime_error("input went away");
        visit(std::span<const Point>(points).subspan(1000));
    };
    REQUIRE_THROWS_WITH(reconstruct_streaming(failing, options, sink), "input went away");
    CHECK(fs::is_empty(options.tmp_dir));
    // An input that grows between the passes is an error, not a silently different result.
    passes = 0;
    const PointScan growing = [&](const std::function<void(std::span<const Point>)>& visit) {
        visit(std::span<const Point>(points).first(++passes == 1 ? 2000 : 3000));
    };
    REQUIRE_THROWS_WITH(reconstruct_streaming(growing, options, sink), Catch::Contains("changed between"));
}

TEST_CASE("the hull filter's fan test agrees with the linear test, on the ring's edges too", "[stream][hull]") {
    std::vector<Point> lattice;
    for (int x = 0; x <= 12; ++x)
        for (int y = 0; y <= 12; ++y)
            if ((x - 6) * (x - 6) + (y - 6) * (y - 6) <= 36) lattice.push_back({double(x), double(y)});
    for (const auto& points : {lattice, scene("mixed", 2000, 21, 0.0, 0.5), scene("circles", 300, 22)}) {
        const std::vector<Point> ring = convex_ring(points);
        REQUIRE(ring.size() >= 3);
        for (std::size_t i = 0; i < ring.size(); ++i)  // strictly convex, counter-clockwise
            REQUIRE(orientation(ring[i], ring[(i + 1) % ring.size()], ring[(i + 2) % ring.size()]) > 0);
        std::vector<Point> probes = points;
        for (int x = -2; x <= 14; ++x)
            for (int y = -2; y <= 14; ++y) probes.push_back({x * 0.5, y * 0.5});
        for (const Point& p : probes) REQUIRE(strictly_inside_fan(ring, p) == strictly_inside(ring, p));
        // The inner box prefilter: every point it holds is strictly inside, and it holds most interior ones.
        const InnerBox box = inner_box(ring);
        std::size_t inside = 0, in_box = 0;
        for (const Point& p : probes) {
            inside += strictly_inside(ring, p);
            in_box += box.contains(p);
            if (box.contains(p)) REQUIRE(strictly_inside(ring, p));
        }
        CHECK(in_box * 3 >= inside);
    }
    CHECK(convex_ring(std::vector<Point>{{0, 0}, {1, 1}, {2, 2}, {1, 1}}).empty());
    // On a sliver of extreme coordinates the box holds only inside points; no ring gives a box that holds nothing.
    const std::vector<Point> sliver{{0, 0}, {1e300, 1e-300}, {-1e300, 1e-300}};
    for (const Point& p : {Point{0, 1e-301}, Point{0, -1e-301}, Point{5e299, 1e-300}, Point{-9e299, 9.5e-301}})
        if (inner_box(sliver).contains(p)) CHECK(strictly_inside(sliver, p));
    CHECK_FALSE(inner_box(std::vector<Point>{}).contains({0, 0}));
}

TEST_CASE("the hull filter's inner box fills a window's octagon", "[stream][hull]") {
    // The octagon of a rectangular window of points: extremes near its corners
    // and anywhere on its sides. The box grows until a corner would leave it.
    const std::vector<Point> octagon{{3, 0}, {9.99, 0.01}, {10, 2}, {9.98, 4.99}, {6, 5}, {0.02, 4.97}, {0, 1}, {0.01, 0.02}};
    const InnerBox box = inner_box(octagon);
    CHECK(box.x0 < 0.2);
    CHECK(box.x1 > 9.8);
    CHECK(box.y0 < 0.15);
    CHECK(box.y1 > 4.85);
    for (const Point& corner : {Point{box.x0, box.y0}, Point{box.x1, box.y0}, Point{box.x1, box.y1}, Point{box.x0, box.y1}})
        CHECK(strictly_inside(octagon, corner));
}

TEST_CASE("the page store reads every list back in order, written in the background, after another is discarded",
          "[stream][spill]") {
    const std::string dir = spill_folder();
    const std::size_t lists = 5;
    std::vector<std::vector<stream::SpilledPoint>> expected(lists);
    {
        // 64-point pages (the smallest), so that the lists' partial last pages share file blocks.
        stream::PageStore store(dir, lists, 1);
        for (PointId id = 0; id < 20000; ++id) {
            const std::size_t k = (id * 7 + id / 13) % lists;
            if (k == 4 && id > 100) continue;  // one list of a single partial page
            const stream::SpilledPoint p{Point{double(id) * 0.5, -double(id)}, id};
            store.add(k, p);
            expected[k].push_back(p);
        }
        store.flush();
        store.discard(2);
        for (std::size_t k : {0u, 1u, 3u, 4u}) {
            REQUIRE(store.count(k) == expected[k].size());
            std::vector<stream::SpilledPoint> got;
            store.read(k, 0, store.pages(k), [&](std::span<const stream::SpilledPoint> page) {
                got.insert(got.end(), page.begin(), page.end());
            });
            REQUIRE(got.size() == expected[k].size());
            for (std::size_t i = 0; i < got.size(); ++i) {
                REQUIRE(got[i].id == expected[k][i].id);
                REQUIRE(got[i].xy == expected[k][i].xy);
            }
        }
    }
    CHECK(fs::is_empty(dir));  // the spill file has no name
}

TEST_CASE("the id map agrees with std::map through inserts, overwrites and erases", "[stream][curves]") {
    stream::IdMap map;
    std::map<PointId, std::uint32_t> expected;
    std::uint64_t state = 12345;
    const auto next = [&] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return state >> 33;
    };
    for (int step = 0; step < 200000; ++step) {
        const auto key = static_cast<PointId>(next() % 5000);  // few keys: long probe runs, many erases
        if (next() % 3 == 0) {
            map.erase(key);
            expected.erase(key);
        } else {
            const auto value = static_cast<std::uint32_t>(next());
            map.set(key, value);
            expected[key] = value;
        }
        if (step % 997 == 0)
            for (PointId k = 0; k < 5000; ++k) {
                const auto it = expected.find(k);
                REQUIRE(map.find(k) == (it == expected.end() ? stream::IdMap::kMissing : it->second));
            }
    }
    CHECK(map.size() == expected.size());
}

TEST_CASE("curve pieces join edges given in any order into the same curves", "[stream][curves]") {
    // Two cycles (5 and 3 vertices) and two paths (4 vertices, and one edge); the
    // ends are said final after all edges (odd rounds) or right after their edge (even ones).
    const std::vector<Edge> edges{{0, 1}, {1, 2}, {2, 3}, {3, 4}, {0, 4}, {5, 6}, {6, 7}, {5, 7},
                                  {8, 9}, {9, 10}, {10, 11}, {12, 13}};
    const std::vector<PointId> ends{8, 11, 12, 13};
    std::vector<std::size_t> order(edges.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    for (int round = 0; round < 200; ++round) {
        std::vector<std::vector<PointId>> curves;
        std::vector<CurveKind> kinds;
        stream::CurvePieces pieces([&](CurveKind kind, std::span<const PointId> ids, std::span<const Point> xy) {
            for (std::size_t i = 0; i < ids.size(); ++i) REQUIRE(xy[i].x == double(ids[i]));
            std::vector<PointId> sorted(ids.begin(), ids.end());
            std::sort(sorted.begin(), sorted.end());
            curves.push_back(sorted);
            kinds.push_back(kind);
        });
        std::shuffle(order.begin(), order.end(), std::mt19937(round));
        // An end is final right after its only edge: a path may be handed on before its middle is joined.
        for (std::size_t k : order) {
            const Edge& e = edges[k];
            pieces.add_edge(e.a, Point{double(e.a), 0}, e.b, Point{double(e.b), 0});
            for (PointId v : {e.a, e.b})
                if (round % 2 == 0 && std::find(ends.begin(), ends.end(), v) != ends.end()) pieces.end_final(v);
        }
        if (round % 2 != 0) {
            CHECK(pieces.open_pieces() == 2);
            for (PointId v : ends) pieces.end_final(v);
        }
        CHECK(pieces.open_pieces() == 0);
        CHECK(pieces.open_vertices() == 0);
        REQUIRE(curves.size() == 4);
        std::vector<std::pair<std::vector<PointId>, CurveKind>> got;
        for (std::size_t c = 0; c < curves.size(); ++c) got.emplace_back(curves[c], kinds[c]);
        std::sort(got.begin(), got.end());
        CHECK(got[0] == std::pair{std::vector<PointId>{0, 1, 2, 3, 4}, CurveKind::closed});
        CHECK(got[1] == std::pair{std::vector<PointId>{5, 6, 7}, CurveKind::closed});
        CHECK(got[2] == std::pair{std::vector<PointId>{8, 9, 10, 11}, CurveKind::open});
        CHECK(got[3] == std::pair{std::vector<PointId>{12, 13}, CurveKind::open});
    }
}

TEST_CASE("a streaming curve run reports progress in order, through the blocks and the write, to the end",
          "[stream][curves][progress]") {
    const auto points = scene("mixed", 20000, 21, 0.0, 0.05);
    StreamOptions options;
    options.block_points = 3000;
    options.tmp_dir = spill_folder();
    std::vector<double> seen;
    options.progress = [&](double done) { seen.push_back(done); };
    bool written = false;
    reconstruct_streaming_curves(scan_of(points, 1777), options, [&](const StreamedCurves& curves) {
        const std::size_t before = seen.size();
        curves.for_each_curve([](std::size_t, const StreamedCurves::Curve&) {});
        CHECK(seen.size() > before);  // the visits report too
        written = true;
    });
    REQUIRE(written);
    REQUIRE(seen.size() > 3);
    CHECK(std::is_sorted(seen.begin(), seen.end()));
    CHECK(seen.front() >= 0.0);
    CHECK(seen.back() == 1.0);
    CHECK(std::count_if(seen.begin(), seen.end(), [](double d) { return d > 0.25 && d <= 0.75; }) > 1);
}
