// Tests for the PLY, LAS and NPY readers and the multi-file entry point, on
// files the tests write themselves; exact points and exact error messages.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "binary_fixtures.hpp"
#include "peel/io/error.hpp"
#include "peel/io/las_reader.hpp"
#include "peel/io/npy_reader.hpp"
#include "peel/io/ply_reader.hpp"
#include "peel/io/point_stream.hpp"
#include "peel/io/read_points.hpp"
#include "peel/io/text_reader.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using peel::Point;
using peel::io::InputFormat;
using peel::io::IoError;
using peel::testing::put;
using peel::testing::write_temp;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Points with fractions that float holds exactly.
const std::vector<Point> kPoints{{1.5, -2.25}, {0.125, 3}, {-7, 8.5}, {1e6, -0.5}};

// Points that need double precision.
const std::vector<Point> kFinePoints{{0.1, 1.0 / 3}, {-1e-300, 2.5e300}, {123456789.0123, -9.87654321}};

// The IoError parse throws; fails the test when none.
template <class Parse>
IoError error_of(Parse parse) {
    try {
        parse();
    } catch (const IoError& e) {
        return e;
    }
    FAIL("no IoError");
    return IoError("", 0, "");
}

// ---- PLY fixtures

// An ascii PLY with a camera element first, extra vertex properties around x and y
// (a list among them) and a face element after the vertices.
std::string ascii_ply(const std::vector<Point>& pts, const std::string& type) {
    std::string s = "ply\nformat ascii 1.0\ncomment made by the test\nobj_info none\n"
                    "element camera 1\nproperty float px\nproperty list uchar int ids\n"
                    "element vertex " + std::to_string(pts.size()) + "\n"
                    "property uchar red\nproperty " + type + " x\nproperty list uchar float normal\n"
                    "property " + type + " y\nproperty int z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                    "0.5 3 1 2 3\n";
    char buf[160];
    for (std::size_t i = 0; i < pts.size(); ++i) {
        std::string list = std::to_string(i % 3);  // the normal list: i % 3 floats after its count
        for (std::size_t k = 0; k < i % 3; ++k) list += " 0.25";
        std::snprintf(buf, sizeof buf, "%zu %.17g %s %.17g 7\n", i % 256, pts[i].x, list.c_str(), pts[i].y);
        s += buf;
    }
    return s + "3 0 1 2\n";
}

// A binary PLY with the same layout: an element of fixed records and one of lists before
// the vertices, typed extras around x and y, and a face element after.
std::string binary_ply(const std::vector<Point>& pts, bool big, const std::string& tx, const std::string& ty,
                       bool vertex_list) {
    std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment typed extras\n"
                    "element camera 2\nproperty double px\nproperty short py\n"
                    "element material 2\nproperty list ushort int ids\nproperty uchar flag\n"
                    "element vertex " + std::to_string(pts.size()) + "\n"
                    "property char a\nproperty " + tx + " x\n" +
                    (vertex_list ? "property list uint short normal\n" : "property ushort b\n") +
                    "property " + ty + " y\nproperty uint c\n";
    s += "element face 2\nproperty list uchar uint vertex_indices\nend_header\n";
    for (int i = 0; i < 2; ++i) {
        put(s, 1.5, big);
        put(s, std::int16_t{-3}, big);
    }
    for (std::uint16_t n : {std::uint16_t{2}, std::uint16_t{0}}) {
        put(s, n, big);
        for (std::uint16_t k = 0; k < n; ++k) put(s, std::int32_t{k}, big);
        put(s, std::uint8_t{9}, big);
    }
    for (std::size_t i = 0; i < pts.size(); ++i) {
        put(s, static_cast<std::int8_t>(-1), big);
        if (tx == "float" || tx == "float32") put(s, static_cast<float>(pts[i].x), big);
        else put(s, pts[i].x, big);
        if (vertex_list) {
            put(s, static_cast<std::uint32_t>(i % 3), big);
            for (std::size_t k = 0; k < i % 3; ++k) put(s, std::int16_t{5}, big);
        } else {
            put(s, std::uint16_t{0xBEEF}, big);
        }
        if (ty == "float" || ty == "float32") put(s, static_cast<float>(pts[i].y), big);
        else put(s, pts[i].y, big);
        put(s, std::uint32_t{0xDEADBEEF}, big);
    }
    for (int f = 0; f < 2; ++f) {
        put(s, std::uint8_t{3}, big);
        for (std::uint32_t k = 0; k < 3; ++k) put(s, k, big);
    }
    return s;
}

}  // namespace

// ------------------------------------------------------------------ PLY

TEST_CASE("PLY ascii: extra properties, lists and other elements are skipped", "[readers][ply]") {
    CHECK(peel::io::parse_ply_points(ascii_ply(kPoints, "float"), "a.ply") == kPoints);
    CHECK(peel::io::parse_ply_points(ascii_ply(kFinePoints, "double"), "a.ply") == kFinePoints);
    std::string crlf;
    for (const char c : ascii_ply(kPoints, "double")) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    CHECK(peel::io::parse_ply_points(crlf, "a.ply") == kPoints);
}

TEST_CASE("PLY binary little and big endian, float and double, fixed and list records", "[readers][ply]") {
    for (bool big : {false, true}) {
        for (bool list : {false, true}) {
            INFO("big " << big << " list " << list);
            CHECK(peel::io::parse_ply_points(binary_ply(kPoints, big, "float", "float", list), "b.ply") == kPoints);
            CHECK(peel::io::parse_ply_points(binary_ply(kFinePoints, big, "double", "double", list), "b.ply") ==
                  kFinePoints);
            CHECK(peel::io::parse_ply_points(binary_ply(kPoints, big, "float32", "float64", list), "b.ply") ==
                  kPoints);
        }
    }
}

TEST_CASE("PLY binary: a large vertex element parses in parallel, in order", "[readers][ply]") {
    std::vector<Point> many;
    for (std::size_t i = 0; i < 300000; ++i) many.push_back({static_cast<double>(i) * 0.5, -static_cast<double>(i)});
    CHECK(peel::io::parse_ply_points(binary_ply(many, false, "double", "float", false), "big.ply") == many);
    CHECK(peel::io::read_ply_points(write_temp("many.ply", peel::testing::ply_file(many, true))) == many);
}

TEST_CASE("PLY ascii: a large body parses in chunks as line by line, errors included", "[readers][ply]") {
    std::vector<Point> many;
    for (std::size_t i = 0; i < 120000; ++i) many.push_back({static_cast<double>(i) * 0.25, 1e-3 * static_cast<double>(i)});
    const std::string text = ascii_ply(many, "double");  // about 4 MB: several chunks
    REQUIRE(text.size() > (std::size_t{3} << 20));
    CHECK(peel::io::parse_ply_points(text, "big.ply") == many);
    std::string blank_lines = text;
    blank_lines.insert(blank_lines.find("\n", blank_lines.size() / 2) + 1, "\n  \n");
    CHECK(peel::io::parse_ply_points(blank_lines, "big.ply") == many);
    // vertex 100001 is on line 16 (header) + 1 (camera) + 100001
    std::string bad = text;
    std::size_t at = 0;
    for (int k = 0; k < 16 + 1 + 100000; ++k) at = bad.find('\n', at) + 1;
    bad[bad.find(' ', at) + 1] = 'q';
    CHECK_THROWS_WITH(peel::io::parse_ply_points(bad, "big.ply"),
                      Catch::StartsWith("big.ply:100018: vertex 100001: expected a number for x, got \"q"));
    const std::size_t face_line = text.size() - std::string("3 0 1 2\n").size();
    const std::string cut = text.substr(0, text.rfind('\n', face_line - 2) + 1);  // without the last vertex
    CHECK_THROWS_WITH(peel::io::parse_ply_points(cut, "big.ply"),
                      "big.ply:120017: vertex 120000: the file is truncated (the header says 120000 vertex records)");
}

TEST_CASE("PLY: an empty vertex element gives no points", "[readers][ply]") {
    CHECK(peel::io::parse_ply_points(binary_ply({}, false, "float", "float", false), "e.ply").empty());
    CHECK(peel::io::parse_ply_points(ascii_ply({}, "float"), "e.ply").empty());
}

TEST_CASE("PLY errors: truncated files name the record", "[readers][ply][errors]") {
    const std::string fixed = binary_ply(kPoints, false, "float", "float", false);
    // cut inside vertex 3 (records of 1+4+2+4+4 = 15 bytes; 2 faces of 13 bytes after them)
    const std::string cut = fixed.substr(0, fixed.size() - 26 - 15 - 8);
    const IoError e = error_of([&] { peel::io::parse_ply_points(cut, "t.ply"); });
    CHECK(std::string(e.what()) == "t.ply:3: vertex 3: the file is truncated (the header says 4 vertex records)");
    CHECK(e.line() == 3);
    CHECK_THROWS_WITH(peel::io::parse_ply_points(fixed.substr(0, fixed.size() - 1), "t.ply"),
                      "t.ply:2: face 2: the file is truncated (the header says 2 face records)");
    const std::string lists = binary_ply(kPoints, true, "double", "double", true);
    CHECK_THROWS_WITH(peel::io::parse_ply_points(lists.substr(0, lists.size() - 26 - 10), "t.ply"),
                      "t.ply:4: vertex 4: the file is truncated (the header says 4 vertex records)");
    const std::string text = ascii_ply(kPoints, "float");
    const std::string no_face = text.substr(0, text.rfind("3 0 1 2\n"));
    CHECK_THROWS_WITH(peel::io::parse_ply_points(no_face, "t.ply"),
                      "t.ply:22: face 1: the file is truncated (the header says 1 face records)");
}

TEST_CASE("PLY errors: an absurd count is a truncated file, not an allocation", "[readers][ply][errors]") {
    const std::string head = "element vertex 1000000000000000\nproperty float x\nproperty float y\n";
    CHECK_THROWS_WITH(peel::io::parse_ply_points("ply\nformat binary_little_endian 1.0\n" + head +
                                                 "end_header\n12345678", "a.ply"),
                      "a.ply:2: vertex 2: the file is truncated (the header says 1000000000000000 vertex records)");
    CHECK_THROWS_WITH(peel::io::parse_ply_points("ply\nformat binary_big_endian 1.0\n" + head +
                                                 "property list uchar int n\nend_header\n12345678", "a.ply"),
                      "a.ply:1: vertex 1: the file is truncated (the header says 1000000000000000 vertex records)");
    CHECK_THROWS_WITH(peel::io::parse_ply_points("ply\nformat ascii 1.0\n" + head + "end_header\n1 2", "a.ply"),
                      "a.ply:8: vertex 2: the file is truncated (the header says 1000000000000000 vertex records)");
}

TEST_CASE("PLY errors: header problems and missing coordinates", "[readers][ply][errors]") {
    CHECK_THROWS_WITH(peel::io::parse_ply_points("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "h.ply"),
                      "h.ply:4: PLY header: no end_header line");
    CHECK_THROWS_WITH(peel::io::parse_ply_points("ply\nformat binary_middle_endian 1.0\nend_header\n", "h.ply"),
                      "h.ply:2: PLY header: unknown format \"binary_middle_endian\"");
    CHECK_THROWS_WITH(peel::io::parse_ply_points("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\n"
                                                 "end_header\n", "h.ply"),
                      "h.ply:4: PLY header: unknown property type \"float128\"");
    CHECK_THROWS_WITH(peel::io::parse_ply_points("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                                 "property float z\nend_header\n1 2\n", "h.ply"),
                      "h.ply: PLY vertex element has no y property");
    CHECK_THROWS_WITH(peel::io::parse_ply_points("ply\nformat ascii 1.0\nelement face 0\nend_header\n", "h.ply"),
                      "h.ply: PLY header has no vertex element");
    CHECK_THROWS_WITH(peel::io::parse_ply_points("PLY\n", "h.ply"), "h.ply:1: not a PLY file: the first line is not \"ply\"");
}

TEST_CASE("PLY errors: bad values and non-finite coordinates name the vertex", "[readers][ply][errors]") {
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nend_header\n";
    CHECK_THROWS_WITH(peel::io::parse_ply_points(head + "1 2\n3 foo\n5 6\n", "v.ply"),
                      "v.ply:8: vertex 2: expected a number for y, got \"foo\"");
    CHECK_THROWS_WITH(peel::io::parse_ply_points(head + "1 2\n3 4\nnan 6\n", "v.ply"),
                      "v.ply:9: vertex 3: coordinate is not finite: x = nan");
    CHECK_THROWS_WITH(peel::io::parse_ply_points(head + "1 2\n3\n5 6\n", "v.ply"),
                      "v.ply:8: vertex 2: too few values (1)");
    CHECK_THROWS_WITH(peel::io::parse_ply_points(head + "1 2\n3 4 5\n5 6\n", "v.ply"),
                      "v.ply:8: vertex 2: expected 2 values, got 3");
    const std::string listed = "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
                               "property list uchar int n\nend_header\n";
    CHECK_THROWS_WITH(peel::io::parse_ply_points(listed + "1 2 1e300 3\n", "v.ply"),
                      "v.ply:8: vertex 1: list n has more items than the line");
    CHECK_THROWS_WITH(peel::io::parse_ply_points(listed + "1 2 1.5 3\n", "v.ply"),
                      "v.ply:8: vertex 1: bad list length for n");
    CHECK(peel::io::parse_ply_points(listed + "1 2 2 3 4\n", "v.ply") == std::vector<Point>{{1, 2}});
    std::vector<Point> bad = kPoints;
    bad[2].y = -kInf;
    CHECK_THROWS_WITH(peel::io::parse_ply_points(binary_ply(bad, false, "double", "double", false), "v.ply"),
                      "v.ply:3: vertex 3: coordinate is not finite: y = -inf");
    CHECK_THROWS_WITH(peel::io::parse_ply_points(binary_ply(bad, true, "double", "double", true), "v.ply"),
                      "v.ply:3: vertex 3: coordinate is not finite: y = -inf");
}

// ------------------------------------------------------------------ LAS

namespace {

// A spec with n points of formats and versions as given.
peel::testing::LasSpec las_spec(unsigned minor, unsigned format, std::size_t n) {
    peel::testing::LasSpec spec;
    spec.minor = minor;
    spec.format = format;
    for (std::size_t i = 0; i < n; ++i) {
        spec.xs.push_back(static_cast<std::int32_t>(i * 7919 % 100003) - 50000);
        spec.ys.push_back(static_cast<std::int32_t>(i * 104729 % 1000003) * (i % 2 ? -1 : 1));
    }
    spec.xs.front() = std::numeric_limits<std::int32_t>::min();
    spec.ys.front() = std::numeric_limits<std::int32_t>::max();
    return spec;
}

}  // namespace

TEST_CASE("LAS: every point data format 0-10 in versions 1.0-1.4, scaled and offset", "[readers][las]") {
    for (unsigned format = 0; format <= 10; ++format) {
        for (unsigned minor = format <= 5 ? 0 : 4; minor <= 4; ++minor) {
            for (std::size_t extra : {std::size_t{0}, std::size_t{13}}) {
                INFO("format " << format << " version 1." << minor << " extra " << extra);
                peel::testing::LasSpec spec = las_spec(minor, format, 50);
                spec.extra_bytes = extra;
                spec.padding = extra;  // the offset to point data is honoured, not assumed
                spec.wide_count = minor == 4 && format >= 6;
                CHECK(peel::io::parse_las_points(peel::testing::las_file(spec), "p.las") ==
                      peel::testing::las_points(spec));
            }
        }
    }
}

TEST_CASE("LAS 1.4: the 64-bit count wins over the legacy one", "[readers][las]") {
    peel::testing::LasSpec spec = las_spec(4, 6, 10);
    spec.wide_count = true;
    std::string bytes = peel::testing::las_file(spec);
    CHECK(peel::io::parse_las_points(bytes, "w.las").size() == 10);
    bytes[107] = 3;  // a legacy count that disagrees
    CHECK(peel::io::parse_las_points(bytes, "w.las").size() == 10);
}

TEST_CASE("LAS: a large file parses in parallel, in order", "[readers][las]") {
    const peel::testing::LasSpec spec = las_spec(2, 3, 200000);
    const std::string path = write_temp("large.las", peel::testing::las_file(spec));
    CHECK(peel::io::read_las_points(path) == peel::testing::las_points(spec));
}

TEST_CASE("LAS errors: truncated, LAZ and bad headers", "[readers][las][errors]") {
    const peel::testing::LasSpec spec = las_spec(2, 1, 5);
    const std::string bytes = peel::testing::las_file(spec);
    CHECK_THROWS_WITH(peel::io::parse_las_points(bytes.substr(0, bytes.size() - 1), "t.las"),
                      "t.las: truncated: the header says 5 point records of 28 bytes from offset 227, "
                      "the file holds 4");
    CHECK_THROWS_WITH(peel::io::parse_las_points(bytes.substr(0, 100), "t.las"), "t.las: truncated LAS header");
    std::string laz = bytes;
    laz[104] = static_cast<char>(0x80 | 1);
    CHECK_THROWS_WITH(peel::io::parse_las_points(laz, "c.las"),
                      "c.las: LAZ (compressed LAS) is not supported (point data format 129 has the compression "
                      "bit set); decompress it first, e.g. with laszip or pdal translate");
    peel::testing::LasSpec vlr = spec;
    vlr.laszip_vlr = true;
    CHECK_THROWS_WITH(peel::io::parse_las_points(peel::testing::las_file(vlr), "v.las"),
                      Catch::Contains("(it has a LASzip VLR); decompress it first, e.g. with laszip or pdal translate"));
    vlr.laszip_vlr = false;
    CHECK_THROWS_WITH(peel::io::read_las_points(write_temp("named.LAZ", bytes)),
                      Catch::EndsWith("named.LAZ: LAZ (compressed LAS) is not supported (the file name ends in .laz); "
                                      "decompress it first, e.g. with laszip or pdal translate"));
    std::string v20 = bytes;
    v20[24] = 2;
    v20[25] = 0;
    CHECK_THROWS_WITH(peel::io::parse_las_points(v20, "h.las"), "h.las: LAS version 2.0 is not supported (1.0 to 1.4 are)");
    std::string f11 = bytes;
    f11[104] = 11;
    CHECK_THROWS_WITH(peel::io::parse_las_points(f11, "h.las"),
                      "h.las: LAS point data format 11 is not supported (0 to 10 are)");
    std::string short_record = bytes;
    short_record[105] = 27;
    CHECK_THROWS_WITH(peel::io::parse_las_points(short_record, "h.las"),
                      "h.las: LAS point record length 27 is shorter than the 28 bytes of point data format 1");
    std::string zero_scale = bytes;
    zero_scale.replace(139, 8, std::string(8, '\0'));
    CHECK_THROWS_WITH(peel::io::parse_las_points(zero_scale, "h.las"), "h.las: LAS header: y scale factor is 0");
    CHECK_THROWS_WITH(peel::io::parse_las_points("LASX" + bytes.substr(4), "h.las"),
                      "h.las: not a LAS file: missing the LASF signature");
}

TEST_CASE("LAS errors: a coordinate that overflows names the record", "[readers][las][errors]") {
    peel::testing::LasSpec spec = las_spec(2, 0, 5);
    spec.scale[0] = 1e308;
    spec.xs = {0, 0, 0, 5, 0};
    CHECK_THROWS_WITH(peel::io::parse_las_points(peel::testing::las_file(spec), "o.las"),
                      "o.las:4: record 4: coordinate is not finite: x = inf");
}

// ------------------------------------------------------------------ NPY

TEST_CASE("NPY: f4 and f8 in both byte orders, (N, 2) and (N, 3), versions 1-3", "[readers][npy]") {
    for (const char* descr : {"<f4", "<f8", ">f4", ">f8"}) {
        for (std::size_t cols : {2, 3}) {
            for (unsigned major : {1u, 2u, 3u}) {
                INFO(descr << " cols " << cols << " v" << major);
                std::string shape = "(";
                shape += std::to_string(kPoints.size()) + ", " + std::to_string(cols) + ")";
                const std::string bytes =
                    peel::testing::npy_file(descr, shape, false, major, peel::testing::npy_rows(kPoints, cols));
                CHECK(peel::io::parse_npy_points(bytes, "a.npy") == kPoints);
            }
        }
    }
    const std::string fine = peel::testing::npy_file("<f8", "(3, 2)", false, 1, peel::testing::npy_rows(kFinePoints, 2));
    CHECK(peel::io::parse_npy_points(fine, "a.npy") == kFinePoints);
    CHECK(peel::io::parse_npy_points(peel::testing::npy_file("<f8", "(0, 2)", false, 1, {}), "a.npy").empty());
}

TEST_CASE("NPY: a large array parses in parallel, in order", "[readers][npy]") {
    std::vector<Point> many;
    for (std::size_t i = 0; i < 300000; ++i) many.push_back({static_cast<double>(i) / 8, 1.0 - static_cast<double>(i)});
    const std::string path = write_temp("many.npy", peel::testing::npy_file(">f8", "(300000, 3)", false, 2,
                                                                            peel::testing::npy_rows(many, 3)));
    CHECK(peel::io::read_npy_points(path) == many);
}

TEST_CASE("NPY errors: refused arrays say why", "[readers][npy][errors]") {
    const auto rows = peel::testing::npy_rows(kPoints, 2);
    const auto npy = [&](const char* descr, const char* shape, bool fortran) {
        return peel::testing::npy_file(descr, shape, fortran, 1, rows);
    };
    CHECK_THROWS_WITH(peel::io::parse_npy_points(npy("<f8", "(4, 2)", true), "f.npy"),
                      "f.npy: NPY arrays in Fortran order are not supported; save a C-order array "
                      "(numpy.ascontiguousarray) so that fortran_order is False");
    CHECK_THROWS_WITH(peel::io::parse_npy_points(npy("<i4", "(4, 2)", false), "f.npy"),
                      "f.npy: NPY dtype '<i4' is not supported; expected '<f4', '<f8', '>f4' or '>f8'");
    CHECK_THROWS_WITH(peel::io::parse_npy_points(npy("<f8", "(8,)", false), "f.npy"),
                      "f.npy: NPY shape (8,) is not supported; expected (N, 2) or (N, 3)");
    CHECK_THROWS_WITH(peel::io::parse_npy_points(npy("<f8", "(2, 4)", false), "f.npy"),
                      "f.npy: NPY shape (2, 4) is not supported; expected (N, 2) or (N, 3)");
    const std::string full = npy("<f8", "(4, 2)", false);
    CHECK_THROWS_WITH(peel::io::parse_npy_points(full.substr(0, full.size() - 1), "f.npy"),
                      "f.npy: truncated: the header says 4 rows of 2 '<f8' values, the file holds 3");
    CHECK_THROWS_WITH(peel::io::parse_npy_points(full.substr(0, 40), "f.npy"), "f.npy: truncated NPY header");
    CHECK_THROWS_WITH(peel::io::parse_npy_points(npy("<f8", "(1000000000000000000, 2)", false), "f.npy"),
                      "f.npy: truncated: the header says 1000000000000000000 rows of 2 '<f8' values, the file holds 4");
    std::string v4 = full;
    v4[6] = 4;
    CHECK_THROWS_WITH(peel::io::parse_npy_points(v4, "f.npy"),
                      "f.npy: NPY version 4.0 is not supported (1.0, 2.0 and 3.0 are)");
    CHECK_THROWS_WITH(peel::io::parse_npy_points("\x93NUMPX" + full.substr(6), "f.npy"),
                      "f.npy: not a NPY file: missing the \\x93NUMPY signature");
    CHECK_THROWS_WITH(peel::io::parse_npy_points(peel::testing::npy_file("<f8", "(4, 2", false, 1, rows), "f.npy"),
                      Catch::StartsWith("f.npy: NPY header: "));
}

TEST_CASE("NPY errors: NaN and infinite values name the record", "[readers][npy][errors]") {
    std::vector<Point> bad = kPoints;
    bad[1].y = kInf;
    bad[3].x = kNaN;
    CHECK_THROWS_WITH(peel::io::parse_npy_points(peel::testing::npy_file("<f4", "(4, 2)", false, 1,
                                                                         peel::testing::npy_rows(bad, 2)),
                                                 "n.npy"),
                      "n.npy:2: record 2: coordinate is not finite: y = inf");
    // the first bad record is reported also when a later task finds its own first
    std::vector<Point> many(400000, Point{1, 2});
    many[350000].x = kNaN;
    many[70000].y = -kInf;
    const IoError e = error_of([&] {
        peel::io::parse_npy_points(
            peel::testing::npy_file("<f8", "(400000, 2)", false, 1, peel::testing::npy_rows(many, 2)), "n.npy");
    });
    CHECK(std::string(e.what()) == "n.npy:70001: record 70001: coordinate is not finite: y = -inf");
}

// ------------------------------------------------------------------ the entry point

TEST_CASE("the format comes from the magic bytes, then the extension, else text", "[readers][detect]") {
    CHECK(peel::io::detect_input_format("ply\nformat", "a.xy") == InputFormat::ply);
    CHECK(peel::io::detect_input_format("LASF\1\2", "a.txt") == InputFormat::las);
    CHECK(peel::io::detect_input_format("\x93NUMPY\1\0", "a") == InputFormat::npy);
    CHECK(peel::io::detect_input_format("1 2\n", "a.PLY") == InputFormat::ply);
    CHECK(peel::io::detect_input_format("", "dir/a.laz") == InputFormat::las);
    CHECK(peel::io::detect_input_format("", "a.npy") == InputFormat::npy);
    CHECK(peel::io::detect_input_format("1 2\n", "a.las.xy") == InputFormat::text);
    CHECK(peel::io::detect_input_format("1 2\n", "las") == InputFormat::text);
    CHECK(peel::io::input_format_name(InputFormat::npy) == "npy");
}

TEST_CASE("read_points picks the reader per file and ids continue across files", "[readers][detect]") {
    const std::vector<Point> text_points{{1, 2}, {3, 4}};
    const peel::testing::LasSpec spec = las_spec(4, 7, 3);
    const std::string text = write_temp("multi.txt", "x y\n1 2\n3 4\n");
    const std::string ply = write_temp("multi.dat", peel::testing::ply_file(kFinePoints, false));  // by magic
    const std::string las = write_temp("multi.las", peel::testing::las_file(spec));
    const std::string npy = write_temp("multi.npy", peel::testing::npy_file("<f8", "(4, 3)", false, 3,
                                                                             peel::testing::npy_rows(kPoints, 3)));
    std::vector<Point> expected = text_points;
    for (const auto& part : {kFinePoints, peel::testing::las_points(spec), kPoints})
        expected.insert(expected.end(), part.begin(), part.end());
    std::vector<double> ticks;
    CHECK(peel::io::read_points({text, ply, las, npy}, [&](double f) { ticks.push_back(f); }) == expected);
    REQUIRE(ticks.size() == 4);
    CHECK(std::is_sorted(ticks.begin(), ticks.end()));
    CHECK(ticks.back() == 1.0);
    CHECK(peel::io::read_points({npy}) == kPoints);
    CHECK(peel::io::read_point_file(text) == text_points);
    CHECK_THROWS_WITH(peel::io::read_points({text, write_temp("broken.ply", "1 2\n")}),
                      Catch::EndsWith("broken.ply:1: not a PLY file: the first line is not \"ply\""));
}

// ------------------------------------------------------------------ robustness

namespace {

// Parses data, letting IoError pass: any other exception (or, under ASan, a bad read) fails the test.
template <class Parse>
void parse_or_raise(Parse parse, const std::string& data) {
    try {
        parse(data, "fuzz");
    } catch (const IoError&) {
    }
}

// Every prefix and many single-byte corruptions of data parse or raise IoError.
template <class Parse>
void check_robust(Parse parse, const std::string& data) {
    for (std::size_t n = 0; n <= data.size(); ++n) CHECK_NOTHROW(parse_or_raise(parse, data.substr(0, n)));
    std::uint64_t state = 12345;
    for (int k = 0; k < 3000; ++k) {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        std::string bad = data;
        bad[(state >> 33) % bad.size()] = static_cast<char>(state >> 56);
        CHECK_NOTHROW(parse_or_raise(parse, bad));
    }
}

}  // namespace

TEST_CASE("truncated and corrupted files raise IoError and nothing else", "[readers][robust]") {
    const auto ply = [](const std::string& d, const std::string& n) { return peel::io::parse_ply_points(d, n); };
    const auto las = [](const std::string& d, const std::string& n) { return peel::io::parse_las_points(d, n); };
    const auto npy = [](const std::string& d, const std::string& n) { return peel::io::parse_npy_points(d, n); };
    check_robust(ply, binary_ply(kPoints, false, "float", "double", true));
    check_robust(ply, binary_ply(kPoints, true, "double", "float", false));
    check_robust(ply, ascii_ply(kPoints, "float"));
    peel::testing::LasSpec spec = las_spec(4, 8, 4);
    spec.laszip_vlr = false;
    check_robust(las, peel::testing::las_file(spec));
    check_robust(npy, peel::testing::npy_file(">f4", "(4, 3)", false, 2, peel::testing::npy_rows(kPoints, 3)));
}

// ---------------------------------------------------------------- chunked reading (the streaming path)

namespace {

// All points a point stream yields, with piece_bytes per read.
std::vector<Point> streamed_points(const std::vector<std::string>& paths, std::size_t piece_bytes) {
    std::vector<Point> out;
    peel::io::PointStream(paths, piece_bytes).scan([&](std::span<const Point> chunk) {
        out.insert(out.end(), chunk.begin(), chunk.end());
    });
    return out;
}

// The message of the whole-file reader's error for path (empty: none).
std::string whole_file_error(const std::string& path) {
    try {
        peel::io::read_points({path});
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

// A text file of n points with a header, comments, blank lines and CRLF endings.
std::string awkward_text(std::size_t n) {
    std::string text = "# made by the tests\r\nx,y,z\r\n";
    for (std::size_t i = 0; i < n; ++i) {
        text += std::to_string(double(i) * 0.5) + "," + std::to_string(double(i % 97) - 3.25) + ",1\r\n";
        if (i % 100 == 7) text += "\r\n# a comment line\r\n";
    }
    return text;
}

}  // namespace

TEST_CASE("the point stream reads text and NPY in pieces exactly as the whole-file readers", "[readers][stream]") {
    const std::string text = write_temp("stream_awkward.csv", awkward_text(5000));
    std::vector<Point> grid;
    for (int i = 0; i < 3000; ++i) grid.push_back({i * 0.25, -i * 1.5});
    const std::string npy =
        write_temp("stream.npy", peel::testing::npy_file("<f8", "(3000, 2)", false, 1, peel::testing::npy_rows(grid, 2)));
    const std::vector<std::string> both{text, npy};
    const std::vector<Point> whole = peel::io::read_points(both);
    REQUIRE(whole.size() == 8000);
    for (std::size_t piece : {std::size_t{64}, std::size_t{1000}, std::size_t{4096}, std::size_t{1} << 25}) {
        INFO(piece << " bytes a piece");
        CHECK(streamed_points(both, piece) == whole);
    }
    CHECK(peel::io::PointStream({npy}).estimated_points() == 3000);
}

TEST_CASE("the point stream reads LAS records in pieces, and names a truncated file as the whole-file reader", "[readers][stream][las]") {
    peel::testing::LasSpec spec = las_spec(4, 7, 3000);
    spec.extra_bytes = 5;
    spec.padding = 11;
    spec.wide_count = true;
    const std::string bytes = peel::testing::las_file(spec);
    const std::string las = write_temp("stream.las", bytes);
    const std::string text = write_temp("stream_before.csv", awkward_text(700));
    const std::vector<std::string> both{text, las};
    const std::vector<Point> whole = peel::io::read_points(both);
    REQUIRE(whole.size() == 3700);
    for (std::size_t piece : {std::size_t{64}, std::size_t{1000}, std::size_t{1} << 25}) {
        INFO(piece << " bytes a piece");
        CHECK(streamed_points(both, piece) == whole);
    }
    CHECK(peel::io::PointStream({las}).estimated_points() == 3000);
    const std::string cut = write_temp("stream_cut.las", bytes.substr(0, bytes.size() - 100));
    const std::string expected = whole_file_error(cut);
    REQUIRE(expected.find("truncated: the header says 3000 point records") != std::string::npos);
    for (std::size_t piece : {std::size_t{64}, std::size_t{1} << 20}) REQUIRE_THROWS_WITH(streamed_points({cut}, piece), expected);
}

namespace {

// A binary PLY whose elements all have one record size: a camera element
// before the vertices, typed extras around x and y, `trailing` stat records after.
std::string fixed_ply(const std::vector<Point>& pts, bool big, std::size_t trailing) {
    std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement camera 1\nproperty double px\nelement vertex " + std::to_string(pts.size()) +
                    "\nproperty uchar a\nproperty double x\nproperty short b\nproperty float y\n"
                    "element stat " + std::to_string(trailing) + "\nproperty double value\nend_header\n";
    put(s, 2.5, big);
    for (const Point& p : pts) {
        put(s, std::uint8_t{7}, big);
        put(s, p.x, big);
        put(s, std::int16_t{-2}, big);
        put(s, static_cast<float>(p.y), big);
    }
    for (std::size_t i = 0; i < trailing; ++i) put(s, 1.0, big);
    return s;
}

}  // namespace

TEST_CASE("the point stream reads binary PLY records in pieces, list PLY files whole, and names truncation as the whole-file reader", "[readers][stream][ply]") {
    std::vector<Point> pts;
    for (int i = 0; i < 2500; ++i) pts.push_back({i * 0.125, float(i % 53) - 7.5f});
    const std::string text = write_temp("stream_ply_before.csv", awkward_text(300));
    for (bool big : {false, true}) {
        INFO((big ? "big" : "little") << " endian");
        const std::string bytes = fixed_ply(pts, big, 3);
        const std::string ply = write_temp("stream_fixed.ply", bytes);
        const std::vector<std::string> both{text, ply};
        const std::vector<Point> whole = peel::io::read_points(both);
        REQUIRE(whole.size() == 2800);
        for (std::size_t piece : {std::size_t{64}, std::size_t{1000}, std::size_t{1} << 25})
            CHECK(streamed_points(both, piece) == whole);
        CHECK(peel::io::PointStream({ply}).estimated_points() == 2500);
        for (std::size_t cut : {std::size_t{4}, std::size_t{100}}) {  // in the trailing element, in the vertices
            const std::string short_ply = write_temp("stream_short.ply", bytes.substr(0, bytes.size() - 24 + 4 - cut));
            const std::string expected = whole_file_error(short_ply);
            REQUIRE_THAT(expected, Catch::Contains("the file is truncated"));
            REQUIRE_THROWS_WITH(streamed_points({short_ply}, 1000), expected);
        }
    }
    // List properties: the whole-file reader.
    const std::string lists = write_temp("stream_lists.ply", binary_ply(kPoints, false, "float", "double", true));
    CHECK(streamed_points({lists}, 64) == peel::io::read_points({lists}));
}

namespace {

// A binary mesh PLY: fixed vertex records, then faces (a signed list count, so
// one can be negative) and `trailing` stat records after them.
std::string mesh_ply(const std::vector<Point>& pts, bool big, std::size_t faces, std::size_t trailing) {
    std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex " + std::to_string(pts.size()) +
                    "\nproperty float x\nproperty float y\nproperty uchar k\nelement face " + std::to_string(faces) +
                    "\nproperty list char int vertex_indices\nproperty uchar flag\nelement stat " +
                    std::to_string(trailing) + "\nproperty double value\nend_header\n";
    for (const Point& p : pts) {
        put(s, static_cast<float>(p.x), big);
        put(s, static_cast<float>(p.y), big);
        put(s, std::uint8_t{1}, big);
    }
    for (std::size_t f = 0; f < faces; ++f) {
        put(s, static_cast<std::int8_t>(f % 5), big);
        for (std::size_t k = 0; k < f % 5; ++k) put(s, static_cast<std::int32_t>(k), big);
        put(s, std::uint8_t{3}, big);
    }
    for (std::size_t i = 0; i < trailing; ++i) put(s, 2.0, big);
    return s;
}

}  // namespace

TEST_CASE("the point stream reads mesh PLY vertices in pieces and walks the faces after them as the whole-file reader",
          "[readers][stream][ply]") {
    std::vector<Point> pts;
    for (int i = 0; i < 3000; ++i) pts.push_back({i * 0.5, float(i % 61) - 2.25f});
    for (bool big : {false, true}) {
        INFO((big ? "big" : "little") << " endian");
        const std::string bytes = mesh_ply(pts, big, 4000, 3);
        const std::string ply = write_temp("stream_mesh.ply", bytes);
        const std::vector<Point> whole = peel::io::read_points({ply});
        REQUIRE(whole.size() == 3000);
        for (std::size_t piece : {std::size_t{64}, std::size_t{1000}, std::size_t{1} << 25}) CHECK(streamed_points({ply}, piece) == whole);
        CHECK(peel::io::PointStream({ply}).estimated_points() == 3000);
        std::string negative = bytes;
        const std::size_t faces_at = bytes.find("end_header\n") + 11 + 3000 * 9;
        negative[faces_at + 1 + 1] = static_cast<char>(-2);  // face 2's count (face 1: count 0, flag)
        const std::pair<std::string, std::string> cases[] = {
            {bytes.substr(0, bytes.size() - 8 * 3 - 5), ":4000: face 4000: the file is truncated"},  // in the faces
            {bytes.substr(0, bytes.size() - 4), ":3: stat 3: the file is truncated"},               // in the stats
            {negative, ":2: face 2: list vertex_indices has a negative length"}};
        for (const auto& [broken, what] : cases) {
            const std::string path = write_temp("stream_mesh_broken.ply", broken);
            const std::string expected = whole_file_error(path);
            INFO(expected);
            REQUIRE_THAT(expected, Catch::Contains(what));
            for (std::size_t piece : {std::size_t{100}, std::size_t{1} << 20}) REQUIRE_THROWS_WITH(streamed_points({path}, piece), expected);
        }
    }
}

TEST_CASE("the point stream reads ascii PLY lines in pieces, errors as the whole-file reader's", "[readers][stream][ply]") {
    std::vector<Point> many;
    for (std::size_t i = 0; i < 20000; ++i) many.push_back({static_cast<double>(i) * 0.25, 1e-3 * static_cast<double>(i)});
    std::string text = ascii_ply(many, "double");  // a camera element before the vertices, a face after
    text.insert(text.find("\n", text.size() / 2) + 1, "\n  \n");
    std::string crlf;
    for (const char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    const std::string before = write_temp("stream_ascii_before.csv", awkward_text(300));
    for (const std::string& body : {text, crlf}) {
        const std::string ply = write_temp("stream_ascii.ply", body);
        const std::vector<Point> whole = peel::io::read_points({before, ply});
        REQUIRE(whole.size() == 20300);
        for (std::size_t piece : {std::size_t{64}, std::size_t{5000}, std::size_t{1} << 25}) {
            INFO(piece << " bytes a piece");
            CHECK(streamed_points({before, ply}, piece) == whole);
        }
    }
    std::string bad = text;
    std::size_t at = 0;
    for (int k = 0; k < 16 + 1 + 15000; ++k) at = bad.find('\n', at) + 1;  // header, camera, 15000 vertices
    bad[bad.find(' ', at) + 1] = 'q';
    const std::size_t face_line = text.size() - std::string("3 0 1 2\n").size();
    const std::string no_vertex = text.substr(0, text.rfind('\n', face_line - 2) + 1);
    const std::string no_face = text.substr(0, face_line);
    for (const auto& [name, body] : {std::pair{"bad", bad}, {"no_vertex", no_vertex}, {"no_face", no_face}}) {
        const std::string path = write_temp(std::string("stream_ascii_") + name + ".ply", body);
        const std::string expected = whole_file_error(path);
        INFO(name << ": " << expected);
        REQUIRE_FALSE(expected.empty());
        for (std::size_t piece : {std::size_t{100}, std::size_t{1} << 20}) REQUIRE_THROWS_WITH(streamed_points({path}, piece), expected);
    }
}

TEST_CASE("the point stream names the file and the line of a bad line deep in a text file", "[readers][stream]") {
    std::string text = awkward_text(3000);
    const std::size_t at = text.find("\n1000.000000,");
    REQUIRE(at != std::string::npos);
    text.replace(at + 1, 4, "10x0");
    const std::string path = write_temp("stream_bad.csv", text);
    const std::string expected = whole_file_error(path);
    REQUIRE_FALSE(expected.empty());
    for (std::size_t piece : {100, 5000}) {
        INFO(piece << " bytes a piece");
        REQUIRE_THROWS_WITH(streamed_points({path}, piece), expected);
    }
    const std::vector<Point> ten(10, Point{1, 2});
    const std::string cut =
        write_temp("stream_cut.npy", peel::testing::npy_file("<f8", "(30, 2)", false, 1, peel::testing::npy_rows(ten, 2)));
    REQUIRE_THROWS_WITH(streamed_points({cut}, 64), Catch::Contains("truncated: the header says 30 rows"));
}

// Regression: the streamed reader took the first piece's columns as final even
// when that piece held only comments, so a header in a later piece was data.
TEST_CASE("the point stream finds a header after pieces of nothing but comments", "[readers][stream]") {
    std::string text;
    for (int i = 0; i < 40; ++i) text += "# a comment line before the header\n";
    text += "id,y,x\n7,2,1\n8,4,3\n";
    const std::string path = write_temp("stream_late_header.csv", text);
    const std::vector<Point> expected{{1, 2}, {3, 4}};
    REQUIRE(peel::io::read_points({path}) == expected);
    for (std::size_t piece : {std::size_t{64}, std::size_t{100}, std::size_t{1000}}) {
        INFO(piece << " bytes a piece");
        CHECK(streamed_points({path}, piece) == expected);
    }
}

namespace {

// A GeoTIFF key directory with one key, stored in the directory itself.
std::string geokeys(std::uint16_t key, std::uint16_t value) {
    std::string out;
    for (std::uint16_t word : {std::uint16_t{1}, std::uint16_t{1}, std::uint16_t{0}, std::uint16_t{1}, key,
                               std::uint16_t{0}, std::uint16_t{1}, value}) {
        out.push_back(static_cast<char>(word & 0xff));
        out.push_back(static_cast<char>(word >> 8));
    }
    return out;
}

}  // namespace

TEST_CASE("inputs_crs reads a LAS WKT record (VLR or EVLR), GeoTIFF EPSG keys and a PLY comment", "[readers][crs]") {
    const std::string wkt = "PROJCS[\"ETRS89 / UTM zone 32N\",AUTHORITY[\"EPSG\",\"25832\"]]";
    peel::testing::LasSpec spec;
    spec.xs = {0, 4, 4};
    spec.ys = {0, 0, 3};
    CHECK(peel::io::inputs_crs({write_temp("crs_none.las", peel::testing::las_file(spec))}).empty());
    spec.laszip_vlr = false;
    spec.projection = {{34735, geokeys(3072, 25832)}, {2112, wkt + std::string(1, '\0')}};
    const std::string both = write_temp("crs_both.las", peel::testing::las_file(spec));
    CHECK(peel::io::inputs_crs({both}) == wkt);  // the WKT record wins
    CHECK(peel::io::read_points({both}) == peel::testing::las_points(spec));
    spec.projection = {{34735, geokeys(2048, 4258)}};
    CHECK(peel::io::inputs_crs({write_temp("crs_geographic.las", peel::testing::las_file(spec))}) == "EPSG:4258");
    spec.projection = {{34735, geokeys(3072, 32767)}};  // user-defined: no code to name
    CHECK(peel::io::inputs_crs({write_temp("crs_user.las", peel::testing::las_file(spec))}).empty());
    spec.minor = 4;
    spec.evlr = true;
    spec.projection = {{2112, wkt}};
    const std::string extended = write_temp("crs_evlr.las", peel::testing::las_file(spec));
    CHECK(peel::io::inputs_crs({extended}) == wkt);
    CHECK(peel::io::read_points({extended}) == peel::testing::las_points(spec));

    const std::string ply = write_temp("crs.ply", "ply\nformat ascii 1.0\ncomment crs EPSG:25832\nelement vertex 1\n"
                                                  "property double x\nproperty double y\nend_header\n1 2\n");
    CHECK(peel::io::inputs_crs({ply}) == "EPSG:25832");
    CHECK(peel::io::inputs_crs({write_temp("crs_text.xy", "3 4\n"), ply}) == "EPSG:25832");
    REQUIRE_THROWS_AS(peel::io::inputs_crs({ply, both}), IoError);
    REQUIRE_THROWS_WITH(peel::io::inputs_crs({ply, both}), Catch::Contains("names another CRS than"));
}
