// Tests of the output writers and AtomicFile: exact bytes, structure, round trips, failures.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <charconv>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "extreme_squares.hpp"
#include "json_check.hpp"
#include "sample_result.hpp"
#include "test_support.hpp"
#include "xml_check.hpp"
#include "peel/io/atomic_file.hpp"
#include "peel/io/error.hpp"
#include "peel/io/ply_reader.hpp"
#include "peel/io/writers.hpp"
// The .ply header function itself: only through it can a test reach the uint variant (2^31 points).
#include "io/write/writers_internal.hpp"

namespace fs = std::filesystem;
using namespace peel;
using io::Format;

namespace {

// Every output format.
constexpr Format kAllFormats[] = {Format::edges, Format::geojson, Format::wkt,      Format::csv,
                                  Format::svg,   Format::geojsonl, Format::obj, Format::ply};

// Writes text to path directly (not through AtomicFile).
void plant(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

using peel::testing::add_curve;
using peel::testing::check_ring;
using peel::testing::check_svg;
using peel::testing::isolated_temp_path;
using peel::testing::lines_of;
using peel::testing::Json;
using peel::testing::parse_json;
using peel::testing::pixel_points;
using peel::testing::position;
using peel::testing::read_file;
using peel::testing::ring_area2;
using peel::testing::Sample;
using peel::testing::temporaries_in;
using peel::testing::XmlDoc;

// A closed-square result over the given four corners (CCW), for extreme coordinates.
Reconstruction square_result() {
    Reconstruction r;
    add_curve(r.curves, CurveKind::closed, {0, 1, 2, 3}, 0, -1);
    r.edges = {{0, 1}, {0, 3}, {1, 2}, {2, 3}};
    return r;
}

// Writes points and edges through a StreamWriter, a few at a time, and commits.
void stream_result(const std::string& path, Format f, std::span<const Point> points, std::span<const Edge> edges,
                   std::size_t batch) {
    io::StreamWriter out(path, f);
    for (std::size_t i = 0; i < points.size(); i += batch)
        out.write_points(points.subspan(i, std::min(batch, points.size() - i)));
    for (std::size_t i = 0; i < edges.size(); i += batch)
        out.write_edges(edges.subspan(i, std::min(batch, edges.size() - i)));
    out.commit();
}

// The header of a .ply: its bytes through "end_header\n".
std::string ply_header_of(const std::string& bytes) {
    const std::size_t end = bytes.find("end_header\n");
    REQUIRE(end != std::string::npos);
    return bytes.substr(0, end + 11);
}

// Lowers RLIMIT_FSIZE for the process while it lives, so file writes fail like a full disk.
class FileSizeLimit {
public:
    explicit FileSizeLimit(rlim_t bytes) {
        ::getrlimit(RLIMIT_FSIZE, &old_);
        old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
        rlimit lowered = old_;
        lowered.rlim_cur = bytes;
        ::setrlimit(RLIMIT_FSIZE, &lowered);
    }
    ~FileSizeLimit() {
        ::setrlimit(RLIMIT_FSIZE, &old_);
        std::signal(SIGXFSZ, old_handler_);
    }

private:
    rlimit old_{};
    void (*old_handler_)(int) = nullptr;
};

}  // namespace

// ---------------------------------------------------------------- formats

TEST_CASE("parse_format accepts the format names in any case", "[writers][format]") {
    CHECK(io::parse_format("edges") == Format::edges);
    CHECK(io::parse_format("geojson") == Format::geojson);
    CHECK(io::parse_format("json") == Format::geojson);
    CHECK(io::parse_format("wkt") == Format::wkt);
    CHECK(io::parse_format("csv") == Format::csv);
    CHECK(io::parse_format("SVG") == Format::svg);
    CHECK(io::parse_format("geojsonl") == Format::geojsonl);
    CHECK(io::parse_format("OBJ") == Format::obj);
    CHECK(io::parse_format("ply") == Format::ply);
    CHECK_FALSE(io::parse_format("txt"));
    CHECK_FALSE(io::parse_format(""));
    CHECK_FALSE(io::parse_format(".svg"));
}

TEST_CASE("format_from_path reads the extension of the file name", "[writers][format]") {
    CHECK(io::format_from_path("out.edges") == Format::edges);
    CHECK(io::format_from_path("a/b.c/out.geojson") == Format::geojson);
    CHECK(io::format_from_path("x.json") == Format::geojson);
    CHECK(io::format_from_path("/tmp/OUT.WKT") == Format::wkt);
    CHECK(io::format_from_path("r.csv") == Format::csv);
    CHECK(io::format_from_path("pic.svg") == Format::svg);
    CHECK(io::format_from_path("feat.geojsonl") == Format::geojsonl);
    CHECK(io::format_from_path("d/m.obj") == Format::obj);
    CHECK(io::format_from_path("mesh.PLY") == Format::ply);
    CHECK_FALSE(io::format_from_path("dir.svg/file"));
    CHECK_FALSE(io::format_from_path("file"));
    CHECK_FALSE(io::format_from_path("dir/.svg"));
    CHECK_FALSE(io::format_from_path("out.svg.bak"));
}

TEST_CASE("format_name is canonical and parses back", "[writers][format]") {
    for (Format f : kAllFormats)
        CHECK(io::parse_format(io::format_name(f)) == f);
    CHECK(io::format_name(Format::geojson) == "geojson");
    CHECK(io::format_name(Format::geojsonl) == "geojsonl");
    CHECK(io::format_name(Format::ply) == "ply");
}

// ---------------------------------------------------------------- .edges, points

TEST_CASE(".edges holds exactly one 'i j' line per edge", "[writers][edges]") {
    const Sample s;
    const std::string path = isolated_temp_path("sample.edges");
    io::write_result(path, Format::edges, s.points, s.result);
    CHECK(read_file(path) ==
          "0 1\n1 2\n3 4\n3 6\n4 5\n5 6\n7 8\n7 10\n8 9\n9 10\n13 14\n13 15\n14 15\n");
    io::write_result(path, Format::edges, {}, Reconstruction{});
    CHECK(read_file(path).empty());
}

TEST_CASE("write_edge_list writes large ids exactly", "[writers][edges]") {
    const std::string path = isolated_temp_path("list.edges");
    const std::vector<Edge> edges{{0, 4294967295u}, {17, 18}};
    io::write_edge_list(path, edges);
    CHECK(read_file(path) == "0 4294967295\n17 18\n");
}

TEST_CASE("write_points round-trips every double exactly", "[writers][points]") {
    const std::vector<Point> points{{0.1, -0.2}, {1e300, -1e-300}, {5e-324, 1.7976931348623157e308},
                                    {123456.789, 3}, {-0.0, 2.5}};
    const std::string path = isolated_temp_path("points.txt");
    io::write_points(path, points);
    const auto lines = lines_of(read_file(path));
    REQUIRE(lines.size() == points.size());
    CHECK(lines[0] == "0.1 -0.2");
    CHECK(lines[1] == "1e+300 -1e-300");
    for (std::size_t i = 0; i < points.size(); ++i) {
        char* end = nullptr;
        const double x = std::strtod(lines[i].c_str(), &end);
        const double y = std::strtod(end, nullptr);
        CHECK(x == points[i].x);
        CHECK(y == points[i].y);
    }
}

// ---------------------------------------------------------------- .wkt

TEST_CASE(".wkt has one geometry per line, rings closed, in curve order", "[writers][wkt]") {
    const Sample s;
    const std::string path = isolated_temp_path("sample.wkt");
    io::write_result(path, Format::wkt, s.points, s.result);
    CHECK(read_file(path) ==
          "LINESTRING (5.1 0.3, 6.000000000000001 1e-07, 7 0.5)\n"
          "POLYGON ((0 0, 4 0, 4 4, 0 4, 0 0), (1 1, 1 3, 3 3, 3 1, 1 1))\n"
          "POLYGON ((20 0, 22 0, 21 1.5, 20 0))\n"
          "MULTIPOINT ((10 10), (-1.5 2.25))\n");
}

TEST_CASE(".wkt of an empty result is empty", "[writers][wkt]") {
    const std::string path = isolated_temp_path("empty.wkt");
    io::write_result(path, Format::wkt, {}, Reconstruction{});
    CHECK(read_file(path).empty());
}

// ---------------------------------------------------------------- .geojson

TEST_CASE(".geojson is a FeatureCollection of polygons, lines and isolated points", "[writers][geojson]") {
    const Sample s;
    const std::string path = isolated_temp_path("sample.geojson");
    io::write_result(path, Format::geojson, s.points, s.result);
    const std::string text = read_file(path);
    const Json doc = parse_json(text);
    CHECK(doc["type"].text == "FeatureCollection");
    const auto& features = doc["features"].items;
    REQUIRE(features.size() == 4);
    for (const Json& f : features) {
        CHECK(f["type"].text == "Feature");
        CHECK_FALSE(f["properties"].has("ids"));
    }
    // Feature ids are the .csv curve ids: the outer curve's, and the first isolated point's.
    const std::vector<double> ids{0, 1, 3, 4};
    for (std::size_t k = 0; k < features.size(); ++k) {
        CHECK(features[k]["id"].number == ids[k]);
        if (k < 3) CHECK(features[k]["properties"]["component"].number == ids[k]);
    }
    CHECK_FALSE(features[3]["properties"].has("component"));
    CHECK(text.find("ids") == std::string::npos);

    SECTION("the open curve comes first, as a LineString") {
        const Json& f = features[0];
        CHECK(f["geometry"]["type"].text == "LineString");
        CHECK(f["properties"]["kind"].text == "open");
        CHECK(f["properties"]["points"].number == 3);
        CHECK(f["properties"]["area"].number == 0);
        CHECK_FALSE(f["properties"].has("holes"));
        const double length = std::hypot(6.000000000000001 - 5.1, 1e-7 - 0.3) +
                              std::hypot(7 - 6.000000000000001, 0.5 - 1e-7);
        CHECK(f["properties"]["length"].number == Approx(length).epsilon(1e-15));
        const auto& coords = f["geometry"]["coordinates"].items;
        REQUIRE(coords.size() == 3);
        for (std::size_t i = 0; i < 3; ++i) CHECK(position(coords[i]) == s.points[i]);
    }
    SECTION("the square with its hole: closed rings, CCW outer, CW hole") {
        const Json& f = features[1];
        CHECK(f["geometry"]["type"].text == "Polygon");
        CHECK(f["properties"]["kind"].text == "polygon");
        CHECK(f["properties"]["points"].number == 8);
        CHECK(f["properties"]["holes"].number == 1);
        CHECK(f["properties"]["length"].number == 24);
        CHECK(f["properties"]["area"].number == 12);
        const auto& rings = f["geometry"]["coordinates"].items;
        REQUIRE(rings.size() == 2);
        check_ring(rings[0], s.points, {3, 4, 5, 6});
        check_ring(rings[1], s.points, {7, 8, 9, 10});
        CHECK(ring_area2(rings[0]) == 32);
        CHECK(ring_area2(rings[1]) == -8);
    }
    SECTION("the triangle follows, then the isolated points") {
        const Json& tri = features[2];
        CHECK(tri["properties"]["holes"].number == 0);
        CHECK(tri["properties"]["area"].number == 1.5);
        REQUIRE(tri["geometry"]["coordinates"].items.size() == 1);
        check_ring(tri["geometry"]["coordinates"].items[0], s.points, {13, 14, 15});
        CHECK(ring_area2(tri["geometry"]["coordinates"].items[0]) > 0);
        const Json& iso = features[3];
        CHECK(iso["geometry"]["type"].text == "MultiPoint");
        CHECK(iso["properties"]["kind"].text == "isolated");
        CHECK(iso["properties"]["points"].number == 2);
        const auto& coords = iso["geometry"]["coordinates"].items;
        REQUIRE(coords.size() == 2);
        CHECK(position(coords[0]) == s.points[11]);
        CHECK(position(coords[1]) == s.points[12]);
    }
}

TEST_CASE(".geojsonl has one Feature per line, the features of .geojson", "[writers][geojsonl]") {
    const Sample s;
    const std::string path = isolated_temp_path("sample.geojsonl");
    io::write_result(path, Format::geojsonl, s.points, s.result);
    const std::vector<std::string> lines = lines_of(read_file(path));
    REQUIRE(lines.size() == 4);
    const std::vector<std::string> collection = lines_of(read_file([&] {
        const std::string p = isolated_temp_path("sample_for_l.geojson");
        io::write_result(p, Format::geojson, s.points, s.result);
        return p;
    }()));
    REQUIRE(collection.size() == 6);  // opening, four features, closing
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const Json f = parse_json(lines[i]);
        CHECK(f["type"].text == "Feature");
        std::string feature = collection[i + 1];
        if (feature.back() == ',') feature.pop_back();
        CHECK(lines[i] == feature);
    }
    CHECK(parse_json(lines[3])["geometry"]["type"].text == "MultiPoint");
    CHECK(read_file(path).back() == '\n');
}

TEST_CASE(".geojsonl of an empty result is empty", "[writers][geojsonl]") {
    const std::string path = isolated_temp_path("empty.geojsonl");
    io::write_result(path, Format::geojsonl, {}, Reconstruction{});
    CHECK(read_file(path).empty());
}

TEST_CASE(".obj lists every point as 'v x y 0', then every edge as 'l i j', 1-based", "[writers][obj]") {
    const Sample s;
    const std::string path = isolated_temp_path("sample.obj");
    io::write_result(path, Format::obj, s.points, s.result);
    const std::vector<std::string> lines = lines_of(read_file(path));
    REQUIRE(lines.size() == s.points.size() + s.result.edges.size());
    CHECK(lines[0] == "v 5.1 0.3 0");
    CHECK(lines[1] == "v 6.000000000000001 1e-07 0");
    for (std::size_t i = 0; i < s.points.size(); ++i) {
        std::istringstream in(lines[i]);
        std::string v, x, y, z;
        in >> v >> x >> y >> z;
        double px = 0, py = 0;
        std::from_chars(x.data(), x.data() + x.size(), px);
        std::from_chars(y.data(), y.data() + y.size(), py);
        CHECK(v == "v");
        CHECK(Point{px, py} == s.points[i]);
        CHECK(z == "0");
    }
    for (std::size_t k = 0; k < s.result.edges.size(); ++k) {
        const Edge& e = s.result.edges[k];
        CHECK(lines[s.points.size() + k] == "l " + std::to_string(e.a + 1) + " " + std::to_string(e.b + 1));
    }
}

// Regression: Open3D read a .ply without z as every point at (0, 0, 0).
TEST_CASE(".ply is binary little endian: the points as doubles x, y, z = 0, the edges as int pairs", "[writers][ply]") {
    const Sample s;
    const std::string path = isolated_temp_path("sample.ply");
    io::write_result(path, Format::ply, s.points, s.result);
    const std::string bytes = read_file(path);
    const std::string header =
        "ply\nformat binary_little_endian 1.0\n"
        "comment peel: input points (vertex) and output edges (0-based vertex ids)" +
        std::string(18 + 18 + 2, ' ') +  // what the counts leave of 20 digits each, and "int" of "uint"
        "\nelement vertex 16\nproperty double x\nproperty double y\nproperty double z\n"
        "element edge 13\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    REQUIRE(bytes.substr(0, header.size()) == header);
    REQUIRE(bytes.size() == header.size() + 24 * 16 + 13 * 8);
    CHECK(io::read_ply_points(path) == s.points);  // the edge element is skipped
    for (std::size_t k = 0; k < s.points.size(); ++k) {
        double xyz[3];
        std::memcpy(xyz, bytes.data() + header.size() + 24 * k, 24);
        CHECK(Point{xyz[0], xyz[1]} == s.points[k]);
        CHECK(xyz[2] == 0.0);
    }
    const char* edges = bytes.data() + header.size() + 24 * 16;
    for (std::size_t k = 0; k < s.result.edges.size(); ++k) {
        std::int32_t ab[2];
        std::memcpy(ab, edges + 8 * k, 8);
        CHECK(Edge{static_cast<PointId>(ab[0]), static_cast<PointId>(ab[1])} == s.result.edges[k]);
    }
}

TEST_CASE(".ply headers have one length whatever the counts and the id width", "[writers][ply]") {
    const std::size_t length = io::detail::ply_header(0, 0, false).size();
    const std::uint64_t most = std::numeric_limits<std::uint64_t>::max();
    for (const auto& [vertices, edges, wide] : std::vector<std::tuple<std::uint64_t, std::uint64_t, bool>>{
             {0, 0, true}, {16, 13, false}, {1, 0, false}, {0, 123456789, false},
             {std::uint64_t{1} << 31, 3000000000, true}, {most, most, true}, {most, 0, false}}) {
        INFO(vertices << " " << edges << " " << wide);
        const std::string header = io::detail::ply_header(vertices, edges, wide);
        CHECK(header.size() == length);
        // Valid PLY: only the comment line carries the padding, every other line single-spaced.
        const std::vector<std::string> lines = lines_of(header);
        REQUIRE(lines.size() == 11);
        for (std::size_t k = 0; k < lines.size(); ++k) {
            if (k == 2) continue;
            CHECK(lines[k].find("  ") == std::string::npos);
            CHECK(lines[k].back() != ' ');
        }
        CHECK(lines[2].rfind("comment peel: ", 0) == 0);
        CHECK(lines[3] == "element vertex " + std::to_string(vertices));
        CHECK(lines[6] == "property double z");
        CHECK(lines[7] == "element edge " + std::to_string(edges));
        CHECK(lines[8] == std::string(wide ? "property uint vertex1" : "property int vertex1"));
    }
    CHECK_FALSE(io::detail::ply_wide_ids(0x7fffffff));
    CHECK(io::detail::ply_wide_ids(std::uint64_t{1} << 31));
}

TEST_CASE(".ply of no edges, and of no points, has the header of the same length", "[writers][ply]") {
    const Sample s;
    const std::string path = isolated_temp_path("lengths.ply");
    io::write_result(path, Format::ply, s.points, s.result);
    const std::size_t length = ply_header_of(read_file(path)).size();
    io::write_result(path, Format::ply, s.points, Reconstruction{});
    const std::string no_edges = read_file(path);
    CHECK(ply_header_of(no_edges).size() == length);
    CHECK(no_edges.size() == length + 24 * 16);
    CHECK(io::read_ply_points(path) == s.points);
    io::write_result(path, Format::ply, {}, Reconstruction{});
    CHECK(read_file(path).size() == length);
    CHECK(io::read_ply_points(path).empty());
}

// ---------------------------------------------------------------- the streaming writer

TEST_CASE("StreamWriter writes the bytes of write_result for every format it streams", "[writers][stream]") {
    const Sample s;
    for (Format f : kAllFormats) {
        if (!io::StreamWriter::supports(f)) continue;
        INFO(io::format_name(f));
        const std::string whole = isolated_temp_path("whole." + std::string(io::format_name(f)));
        io::write_result(whole, f, s.points, s.result);
        for (const std::size_t batch : {std::size_t{1}, std::size_t{5}, std::size_t{100}}) {
            const std::string streamed = isolated_temp_path("streamed." + std::string(io::format_name(f)));
            stream_result(streamed, f, s.points, s.result.edges, batch);
            CHECK(read_file(streamed) == read_file(whole));
            CHECK(temporaries_in(fs::path(streamed).parent_path()).empty());
        }
        // Nothing at all: a .ply is still its header with both counts 0.
        io::write_result(whole, f, {}, Reconstruction{});
        const std::string empty = isolated_temp_path("empty." + std::string(io::format_name(f)));
        stream_result(empty, f, {}, {}, 1);
        CHECK(read_file(empty) == read_file(whole));
    }
    CHECK(io::StreamWriter::supports(Format::ply));
    CHECK_FALSE(io::StreamWriter::supports(Format::geojson));
}

TEST_CASE("a streamed .ply reads back through the PLY reader, over several buffer flushes",
          "[writers][stream][ply]") {
    std::vector<Point> points(200000);  // 3.2 MB of vertex records: the reserved header is long flushed
    std::vector<Edge> edges;
    for (std::size_t i = 0; i < points.size(); ++i) {
        points[i] = {static_cast<double>(i) * 0.25, std::cos(static_cast<double>(i))};
        if (i > 0) edges.push_back({static_cast<PointId>(i - 1), static_cast<PointId>(i)});
    }
    const std::string path = isolated_temp_path("long.ply");
    stream_result(path, Format::ply, points, edges, 4096);
    CHECK(io::read_ply_points(path) == points);
    const std::string bytes = read_file(path);
    const std::string header = ply_header_of(bytes);
    CHECK(header.find("\nelement vertex 200000\n") != std::string::npos);
    CHECK(header.find("\nelement edge 199999\n") != std::string::npos);
    REQUIRE(bytes.size() == header.size() + 24 * points.size() + 8 * edges.size());
    std::uint32_t last[2];
    std::memcpy(last, bytes.data() + bytes.size() - 8, 8);
    CHECK(last[0] == 199998u);
    CHECK(last[1] == 199999u);
}

TEST_CASE("StreamWriter leaves no file when it is not committed, and refuses points after edges",
          "[writers][stream]") {
    const Sample s;
    const std::string path = isolated_temp_path("uncommitted.ply");
    {
        io::StreamWriter out(path, Format::ply);
        out.write_points(s.points);
        out.write_edges(s.result.edges);
        CHECK_THROWS_AS(out.write_points(s.points), std::logic_error);
    }
    CHECK_FALSE(fs::exists(path));
    CHECK(temporaries_in(fs::path(path).parent_path()).empty());
}

TEST_CASE(".geojson of an empty result has no features and no MultiPoint", "[writers][geojson]") {
    const std::string path = isolated_temp_path("empty.geojson");
    io::write_result(path, Format::geojson, {}, Reconstruction{});
    const Json doc = parse_json(read_file(path));
    CHECK(doc["type"].text == "FeatureCollection");
    CHECK(doc["features"].items.empty());
}

TEST_CASE(".geojson writes null, never inf, for an area that overflows", "[writers][geojson]") {
    const std::vector<Point> points{{-1.7e308, -1.7e308}, {1.7e308, -1.7e308}, {1.7e308, 1.7e308},
                                    {-1.7e308, 1.7e308}};
    const std::string path = isolated_temp_path("huge.geojson");
    io::write_result(path, Format::geojson, points, square_result());
    const Json doc = parse_json(read_file(path));
    CHECK(doc["features"].items[0]["properties"]["area"].type == Json::Type::null);
    check_ring(doc["features"].items[0]["geometry"]["coordinates"].items[0], points, {0, 1, 2, 3});
}

// ---------------------------------------------------------------- .csv

TEST_CASE(".csv rows parse back to the curves and exact coordinates", "[writers][csv]") {
    const Sample s;
    const std::string path = isolated_temp_path("sample.csv");
    io::write_result(path, Format::csv, s.points, s.result);
    const auto lines = lines_of(read_file(path));
    REQUIRE(lines.size() == 1 + 3 + 4 + 4 + 3 + 2);
    CHECK(lines[0] == "curve,kind,order,point,x,y,parent,component,junction");
    struct Row {
        std::size_t curve;
        std::string kind;
        std::size_t order;
        PointId id;
        long parent;
    };
    const std::vector<Row> expected{
        {0, "open", 0, 0, -1},   {0, "open", 1, 1, -1},   {0, "open", 2, 2, -1},   {1, "outer", 0, 3, -1},
        {1, "outer", 1, 4, -1},  {1, "outer", 2, 5, -1},  {1, "outer", 3, 6, -1},  {2, "hole", 0, 7, 1},
        {2, "hole", 1, 8, 1},    {2, "hole", 2, 9, 1},    {2, "hole", 3, 10, 1},   {3, "outer", 0, 13, -1},
        {3, "outer", 1, 14, -1}, {3, "outer", 2, 15, -1}, {4, "isolated", 0, 11, -1}, {5, "isolated", 0, 12, -1}};
    for (std::size_t r = 0; r < expected.size(); ++r) {
        INFO("row " << r + 1 << ": " << lines[r + 1]);
        std::vector<std::string> cells;
        std::istringstream in(lines[r + 1]);
        for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
        REQUIRE(cells.size() == 9);
        CHECK(std::stoul(cells[0]) == expected[r].curve);
        CHECK(cells[1] == expected[r].kind);
        CHECK(std::stoul(cells[2]) == expected[r].order);
        const PointId id = static_cast<PointId>(std::stoul(cells[3]));
        CHECK(id == expected[r].id);
        CHECK(std::strtod(cells[4].c_str(), nullptr) == s.points[id].x);
        CHECK(std::strtod(cells[5].c_str(), nullptr) == s.points[id].y);
        CHECK(std::stol(cells[6]) == expected[r].parent);
        CHECK(std::stoul(cells[7]) == expected[r].curve);  // each curve its own component here
        CHECK(cells[8] == "0");
    }
    CHECK(lines[2] == "0,open,1,1,6.000000000000001,1e-07,-1,0,0");
}

TEST_CASE(".csv of an empty result is the header only", "[writers][csv]") {
    const std::string path = isolated_temp_path("empty.csv");
    io::write_result(path, Format::csv, {}, Reconstruction{});
    CHECK(read_file(path) == "curve,kind,order,point,x,y,parent,component,junction\n");
}

// ---------------------------------------------------------------- .svg

TEST_CASE(".svg is well-formed with one element per curve", "[writers][svg]") {
    const Sample s;
    const std::string path = isolated_temp_path("sample.svg");
    io::write_result(path, Format::svg, s.points, s.result);
    const XmlDoc doc = check_svg(path);
    CHECK(doc.counts.at("polygon") == 3);
    CHECK(doc.counts.at("polyline") == 1);
    CHECK(doc.counts.at("title") == 1);
    CHECK(doc.texts.find("2 outer boundaries") != std::string::npos);
    CHECK(doc.texts.find("1 hole") != std::string::npos);
    CHECK(doc.texts.find("1 open curve") != std::string::npos);
    CHECK(doc.texts.find("2 isolated points") != std::string::npos);
    CHECK(doc.texts.find("16 input points") != std::string::npos);
    // y points up: the square's first corner (0,0) is below its third (4,4).
    const std::vector<Point> outer = pixel_points(doc, "polygon");
    REQUIRE(outer.size() == 4);
    CHECK(outer[0].y > outer[2].y);
    CHECK(outer[0].x < outer[2].x);
}

TEST_CASE(".svg of an empty result is still a valid picture", "[writers][svg]") {
    const std::string path = isolated_temp_path("empty.svg");
    io::write_result(path, Format::svg, {}, Reconstruction{});
    const XmlDoc doc = check_svg(path);
    CHECK(doc.counts.count("polygon") == 0);
    CHECK(doc.counts.count("polyline") == 0);
}

TEST_CASE(".svg maps extreme coordinate ranges to finite, spread-out pixels", "[writers][svg]") {
    for (const auto& [what, points] : peel::testing::extreme_squares()) {
        INFO(what);
        const std::string path = isolated_temp_path("extreme.svg");
        io::write_result(path, Format::svg, points, square_result());
        const XmlDoc doc = check_svg(path);
        const std::vector<Point> px = pixel_points(doc, "polygon");
        REQUIRE(px.size() == 4);
        CHECK(px[2].x - px[0].x > 500.0);  // a square fills the width ...
        CHECK(px[0].y - px[2].y > 500.0);  // ... and as much height, y up
        CHECK(std::abs((px[2].x - px[0].x) - (px[0].y - px[2].y)) < 1.0);
    }
}

TEST_CASE(".svg handles a single point and a horizontal line", "[writers][svg]") {
    Reconstruction r;
    std::vector<Point> points;
    SECTION("one point") {
        points = {{3, 3}};
        r.isolated = {0};
    }
    SECTION("a flat line") {
        points = {{0, 1}, {1e6, 1}};
        add_curve(r.curves, CurveKind::open, {0, 1}, -1, -1);
        r.edges = {{0, 1}};
    }
    const std::string path = isolated_temp_path("degenerate.svg");
    io::write_result(path, Format::svg, points, r);
    check_svg(path);
}

TEST_CASE(".svg draws an evenly strided subset of very many points and says so", "[writers][svg]") {
    std::vector<Point> points(250001);
    for (std::size_t i = 0; i < points.size(); ++i)
        points[i] = {std::cos(static_cast<double>(i)) * 100.0, std::sin(static_cast<double>(i) * 1.3) * 50.0};
    const std::string path = isolated_temp_path("many.svg");
    io::write_result(path, Format::svg, points, Reconstruction{});
    const XmlDoc doc = check_svg(path);
    const std::string text = read_file(path);
    std::size_t dots = 0;
    for (std::size_t at = text.find("h0"); at != std::string::npos; at = text.find("h0", at + 2)) ++dots;
    // --svg-points sample (the default): at most 20000 dots, every 13th point, plus the legend's dot swatch.
    CHECK(dots == 19231 + 1);
    CHECK(doc.texts.find("1 in 13") != std::string::npos);
    CHECK(doc.texts.find("250001 input points") != std::string::npos);
}

// ---------------------------------------------------------------- AtomicFile

TEST_CASE("AtomicFile writes nothing until commit", "[writers][atomic]") {
    const std::string path = isolated_temp_path("atomic.txt");
    {
        io::AtomicFile out(path);
        out.write("hello");
        CHECK_FALSE(fs::exists(path));
        // An O_TMPFILE temporary has no name until commit; a mkstemp one is the only name.
        CHECK(temporaries_in(fs::path(path).parent_path()).size() == (out.unnamed() ? 0u : 1u));
    }
    CHECK_FALSE(fs::exists(path));
    CHECK(temporaries_in(fs::path(path).parent_path()).empty());
}

TEST_CASE("AtomicFile commits exact bytes, numbers and large content", "[writers][atomic]") {
    const std::string path = isolated_temp_path("atomic-big.txt");
    std::string expected;
    {
        io::AtomicFile out(path);
        out.write_number(0.1);
        out.write(" ");
        out.write_number(1e300);
        out.write(" ");
        out.write_number(-0.0);
        out.write(" ");
        out.write_number(5e-324);
        out.write(" ");
        out.write_number(18446744073709551615ull);
        out.write("\n");
        expected = "0.1 1e+300 -0 5e-324 18446744073709551615\n";
        const std::string block(1000, 'x');
        for (int i = 0; i < 3000; ++i) {  // 3 MB: several buffer flushes
            out.write(block);
            expected += block;
        }
        out.commit();
        CHECK(out.path() == path);
    }
    CHECK(read_file(path) == expected);
    CHECK((fs::status(path).permissions() & fs::perms::others_read) != fs::perms::none);
    CHECK(temporaries_in(fs::path(path).parent_path()).empty());
}

TEST_CASE("AtomicFile overwrites bytes in place, buffered or already flushed", "[writers][atomic]") {
    const std::string path = isolated_temp_path("overwrite.txt");
    std::string expected(3000000, 'x');  // several buffer flushes
    {
        io::AtomicFile out(path);
        out.write(expected);
        out.overwrite(0, "head");
        out.overwrite(1500000, "middle");
        out.write("tail");
        out.overwrite(expected.size(), "TA");  // bytes still in the buffer
        out.write("!");
        CHECK_THROWS_AS(out.overwrite(expected.size() + 4, "xy"), std::out_of_range);
        out.commit();
        CHECK_THROWS_AS(out.overwrite(0, "late"), io::IoError);
    }
    expected.replace(0, 4, "head");
    expected.replace(1500000, 6, "middle");
    expected += "TAil!";
    CHECK(read_file(path) == expected);
}

TEST_CASE("AtomicFile leaves an existing file untouched when not committed", "[writers][atomic]") {
    const std::string path = isolated_temp_path("keep.txt");
    plant(path, "old contents\n");
    try {
        io::AtomicFile out(path);
        out.write("new contents that never land\n");
        throw std::runtime_error("writer failed half way");
    } catch (const std::runtime_error&) {
    }
    CHECK(read_file(path) == "old contents\n");
    CHECK(temporaries_in(fs::path(path).parent_path()).empty());
}

TEST_CASE("AtomicFile replaces an existing file on commit", "[writers][atomic]") {
    const std::string path = isolated_temp_path("replace.txt");
    plant(path, "old\n");
    io::AtomicFile out(path);
    out.write("new\n");
    out.commit();
    CHECK(read_file(path) == "new\n");
}

TEST_CASE("AtomicFile raises IoError naming the path when it cannot create the output",
          "[writers][atomic]") {
    SECTION("a missing folder") {
        const std::string path = isolated_temp_path("no-such-folder") + "/out.svg";
        try {
            io::AtomicFile out(path);
            FAIL("no error");
        } catch (const io::IoError& e) {
            CHECK(e.file() == path);
            CHECK(std::string(e.what()).find(path) != std::string::npos);
            CHECK(std::string(e.what()).find("cannot create output: No such file or directory") != std::string::npos);
        }
    }
    SECTION("a path under a regular file") {
        const std::string file = isolated_temp_path("plain-file");
        plant(file, "x");
        CHECK_THROWS_WITH(io::AtomicFile(file + "/out.svg"),
                          Catch::Contains(file + "/out.svg") && Catch::Contains("cannot create output"));
    }
    SECTION("a read-only folder") {
        const std::string dir = isolated_temp_path("read-only");
        fs::create_directories(dir);
        fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
        const bool enforced = !std::ofstream(dir + "/probe").good();
        fs::remove(dir + "/probe");
        if (enforced) {
            CHECK_THROWS_WITH(io::write_result(dir + "/out.svg", Format::svg, {}, Reconstruction{}),
                              Catch::Contains(dir + "/out.svg") && Catch::Contains("cannot create output"));
        } else {
            WARN("permissions are not enforced for this user (root): read-only case not checked here");
        }
        fs::permissions(dir, fs::perms::owner_all);
        CHECK(temporaries_in(dir).empty());
    }
}

// A full disk cannot be arranged here; RLIMIT_FSIZE makes write(2) fail (EFBIG)
// the same way, exercising the checks in flush_buffer and commit.
TEST_CASE("AtomicFile turns a failing write into IoError and leaves no file", "[writers][atomic]") {
    const std::string path = isolated_temp_path("limited.txt");
    plant(path, "old contents\n");
    const std::size_t size = GENERATE(std::size_t{100000}, std::size_t{3000000});  // fails in commit / in write
    try {
        FileSizeLimit limit(65536);
        io::AtomicFile out(path);
        out.write(std::string(size, 'y'));
        out.commit();
        FAIL("no error");
    } catch (const io::IoError& e) {
        CHECK(e.file() == path);
        CHECK(std::string(e.what()).find("write failed: File too large") != std::string::npos);
    }
    CHECK(read_file(path) == "old contents\n");
    CHECK(temporaries_in(fs::path(path).parent_path()).empty());
}

TEST_CASE("AtomicFile raises IoError when the rename fails", "[writers][atomic]") {
    const std::string path = isolated_temp_path("a-folder");
    {
        io::AtomicFile out(path);
        out.write("x");
        fs::create_directories(path + "/inside");  // a folder takes the name before the commit
        CHECK_THROWS_WITH(out.commit(), Catch::Contains(path) && Catch::Contains("cannot replace output"));
    }
    CHECK(fs::is_directory(path + "/inside"));
    CHECK(temporaries_in(fs::path(path).parent_path()).empty());
}

TEST_CASE("AtomicFile refuses a folder and a loop of links, creating nothing", "[writers][atomic]") {
    const std::string folder = isolated_temp_path("out-folder");
    fs::create_directories(folder + "/inside");
    CHECK_THROWS_WITH(io::AtomicFile(folder), Catch::Contains(folder) && Catch::Contains("it is a folder"));
    CHECK(fs::is_directory(folder + "/inside"));
    const std::string loop = isolated_temp_path("loop.txt");
    fs::create_symlink(loop, loop);
    CHECK_THROWS_WITH(io::AtomicFile(loop), Catch::Contains("too many levels of symbolic links"));
    CHECK(fs::is_symlink(loop));
    CHECK(temporaries_in(fs::path(loop).parent_path()).empty());
}

// Regression: a symlink output was replaced by a file and its target left as it was.
TEST_CASE("AtomicFile writes a symlink's target atomically in the target's folder and keeps the link",
          "[writers][atomic]") {
    const std::string target = isolated_temp_path("sym-target.txt");
    const fs::path other = fs::path(target).parent_path() / "other";
    fs::create_directories(other);
    const std::string real = (other / "real.txt").string();
    plant(real, "old\n");
    fs::create_symlink("other/real.txt", target);  // relative, taken from the link's folder
    const std::string second = (fs::path(target).parent_path() / "second-link").string();
    fs::create_symlink(target, second);  // a chain of two links
    {
        io::AtomicFile out(second);
        CHECK_FALSE(out.direct());
        out.write("new\n");
        out.commit();
    }
    CHECK(fs::is_symlink(target));
    CHECK(fs::is_symlink(second));
    CHECK(read_file(real) == "new\n");
    CHECK(temporaries_in(other).empty());
    SECTION("a dangling link creates its target") {
        fs::remove(real);
        io::AtomicFile out(target);
        out.write("made\n");
        out.commit();
        CHECK(fs::is_symlink(target));
        CHECK(read_file(real) == "made\n");
    }
}

TEST_CASE("AtomicFile keeps the mode of the file it replaces", "[writers][atomic]") {
    const std::string path = isolated_temp_path("mode.txt");
    plant(path, "old\n");
    fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    io::AtomicFile out(path);
    out.write("new\n");
    out.commit();
    CHECK(fs::status(path).permissions() == (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read));
    CHECK(read_file(path) == "new\n");
}

// Reads everything from fd until every writer closed it.
std::string drain(int fd) {
    std::string got;
    char chunk[4096];
    for (ssize_t n; (n = ::read(fd, chunk, sizeof chunk)) > 0;) got.append(chunk, static_cast<std::size_t>(n));
    return got;
}

// Regression: a FIFO output was replaced by a regular file and its reader got 0 bytes.
TEST_CASE("AtomicFile writes through a FIFO, a descriptor and /dev/null, with no rename", "[writers][atomic]") {
    const std::string text = std::string(3000000, 'z') + "end\n";
    SECTION("a FIFO, its header rewritten through a spool") {
        const std::string fifo = isolated_temp_path("out.fifo");
        REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
        const bool rewrites = GENERATE(false, true);
        auto reader = std::async(std::launch::async, [&] {
            const int fd = ::open(fifo.c_str(), O_RDONLY);
            std::string got = drain(fd);
            ::close(fd);
            return got;
        });
        {
            io::AtomicFile out(fifo, rewrites, fs::path(fifo).parent_path());
            CHECK(out.direct());
            out.write("HEAD");
            out.write(text);
            if (rewrites) out.overwrite(0, "head");
            else CHECK_THROWS_AS(out.overwrite(0, "head"), std::logic_error);
            out.commit();
        }
        CHECK(reader.get() == (rewrites ? "head" : "HEAD") + text);
        CHECK(fs::is_fifo(fifo));
        CHECK(temporaries_in(fs::path(fifo).parent_path()).empty());
    }
    SECTION("a pipe named /dev/fd/N, and /proc/self/fd/N") {
        int ends[2];
        REQUIRE(::pipe(ends) == 0);
        auto reader = std::async(std::launch::async, [&] { return drain(ends[0]); });
        for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/"}) {
            io::AtomicFile out(prefix + std::to_string(ends[1]));
            CHECK(out.direct());
            out.write(prefix);
            out.commit();
        }
        ::close(ends[1]);
        CHECK(reader.get() == "/dev/fd//proc/self/fd/");
        ::close(ends[0]);
    }
    SECTION("/dev/null stays the device") {
        io::AtomicFile out("/dev/null");
        CHECK(out.direct());
        out.write(text);
        out.commit();
        CHECK(fs::is_character_file("/dev/null"));
    }
}

TEST_CASE("output identities: the same file through links, new files by path, and check_output", "[writers][atomic]") {
    const std::string path = isolated_temp_path("ident.txt");
    plant(path, "x\n");
    const std::string link = (fs::path(path).parent_path() / "link.txt").string();
    fs::create_symlink(path, link);
    REQUIRE(io::output_file_id(link).has_value());
    CHECK(io::output_file_id(link) == io::input_file_id(path));
    CHECK(io::same_output(path, link));
    const std::string fresh = (fs::path(path).parent_path() / "fresh.txt").string();
    CHECK_FALSE(io::output_file_id(fresh).has_value());
    CHECK(io::same_output(fresh, (fs::path(path).parent_path() / "." / "fresh.txt").string()));
    CHECK_FALSE(io::same_output(fresh, path));
    CHECK_NOTHROW(io::check_output(fresh));
    CHECK_FALSE(fs::exists(fresh));
    CHECK_THROWS_WITH(io::check_output(fs::path(path).parent_path()), Catch::Contains("it is a folder"));
    const std::string fifo = (fs::path(path).parent_path() / "probe.fifo").string();
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    CHECK_NOTHROW(io::check_output(fifo));  // returns at once: a FIFO is not opened to be checked
}

// ---------------------------------------------------------------- writers on failure

TEST_CASE("every writer leaves no output file when it fails", "[writers][atomic]") {
    const Sample s;
    Reconstruction bad = s.result;
    bad.curves.ids[1] = 99;  // beyond the 16 points
    for (Format f : kAllFormats) {
        const std::string path = isolated_temp_path("bad." + std::string(io::format_name(f)));
        CHECK_THROWS_AS(io::write_result(path, f, s.points, bad), io::IoError);
        CHECK_FALSE(fs::exists(path));
        plant(path, "old\n");
        CHECK_THROWS_AS(io::write_result(path, f, s.points, bad), io::IoError);
        CHECK(read_file(path) == "old\n");
        CHECK(temporaries_in(fs::path(path).parent_path()).empty());
    }
}

TEST_CASE("every writer fails cleanly when the disk fills half way", "[writers][atomic]") {
    std::vector<Point> points(100000);
    Reconstruction r;
    std::vector<PointId> ids(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        points[i] = {static_cast<double>(i) * 0.1, std::sin(static_cast<double>(i))};
        ids[i] = static_cast<PointId>(i);
        if (i > 0) r.edges.push_back({static_cast<PointId>(i - 1), static_cast<PointId>(i)});
    }
    add_curve(r.curves, CurveKind::open, ids, -1, -1);
    for (Format f : kAllFormats) {
        const std::string path = isolated_temp_path("full." + std::string(io::format_name(f)));
        {
            FileSizeLimit limit(65536);
            CHECK_THROWS_WITH(io::write_result(path, f, points, r), Catch::Contains("write failed"));
        }
        CHECK_FALSE(fs::exists(path));
        CHECK(temporaries_in(fs::path(path).parent_path()).empty());
        if (!io::StreamWriter::supports(f)) continue;
        {
            FileSizeLimit limit(65536);
            CHECK_THROWS_WITH(stream_result(path, f, points, r.edges, 10000), Catch::Contains("write failed"));
        }
        CHECK_FALSE(fs::exists(path));
        CHECK(temporaries_in(fs::path(path).parent_path()).empty());
    }
}

TEST_CASE("every writer raises IoError for a missing folder", "[writers][atomic]") {
    const Sample s;
    for (Format f : kAllFormats) {
        const std::string path = isolated_temp_path("missing") + "/out." + std::string(io::format_name(f));
        CHECK_THROWS_WITH(io::write_result(path, f, s.points, s.result), Catch::Contains(path));
    }
}

// The id lines are formatted a block of 1024 edges at a time: the largest ids
// (ten digits, eleven would not fit) and a count that is not a whole number of blocks.
TEST_CASE(".edges and .obj lines for the largest ids, over several blocks", "[writers][edges]") {
    std::vector<Edge> edges;
    for (PointId k = 0; k < 2500; ++k) edges.push_back({k, 0xfffffffeu - k});
    edges.push_back({0xfffffffeu, 0xffffffffu});
    for (PointId k = 0; k < 70000; ++k) edges.push_back({3 * k, 3 * k + 1 + k % 7});  // blocks formatted in parallel
    std::string expected_edges, expected_obj;
    for (const Edge& e : edges) {
        expected_edges += std::to_string(e.a) + " " + std::to_string(e.b) + "\n";
        expected_obj += "l " + std::to_string(std::uint64_t{e.a} + 1) + " " + std::to_string(std::uint64_t{e.b} + 1) + "\n";
    }
    const std::string edges_path = isolated_temp_path("largest_ids.edges"), obj_path = isolated_temp_path("largest_ids.obj");
    stream_result(edges_path, Format::edges, {}, edges, 700);
    stream_result(obj_path, Format::obj, {}, edges, 66000);
    CHECK(read_file(edges_path) == expected_edges);
    CHECK(read_file(obj_path) == expected_obj);
}
