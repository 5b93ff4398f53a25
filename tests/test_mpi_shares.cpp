// The shares peel-mpi's ranks read: record ranges (PointStream::scan_records)
// for NPY, LAS and binary PLY inputs, and parts split by line-aligned byte
// ranges (io::InputPart) where text or ascii PLY inputs are among them. Taken
// as one sequence, every split gives the points of scan() in order, and a bad
// record or line is reported, by the share that holds it, as scan() reports it.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "binary_fixtures.hpp"
#include "peel/io/error.hpp"
#include "peel/io/point_stream.hpp"
#include "test_support.hpp"

namespace {

using peel::Point;
using peel::io::PointStream;

// The points of records [first, last) of the stream.
std::vector<Point> share_points(const PointStream& stream, std::uint64_t first, std::uint64_t last) {
    std::vector<Point> out;
    stream.scan_records(first, last, [&](std::span<const Point> chunk) { out.insert(out.end(), chunk.begin(), chunk.end()); });
    return out;
}

// Every point of the stream, as scan() reads it.
std::vector<Point> all_points(const PointStream& stream) {
    std::vector<Point> out;
    stream.scan([&](std::span<const Point> chunk) { out.insert(out.end(), chunk.begin(), chunk.end()); });
    return out;
}

// Three files of the three headered formats, 700, 500 and 300 points.
std::vector<std::string> headered_files() {
    const std::vector<Point> a = peel::testing::scene("circles", 700, 1);
    const std::vector<Point> c = peel::testing::scene("arcs", 300, 3);
    peel::testing::LasSpec las;
    for (int k = 0; k < 500; ++k) {
        las.xs.push_back(k * 37 % 1000);
        las.ys.push_back(k * 91 % 777);
    }
    const std::string npy = peel::testing::temp_path("shares_a.npy");
    const std::string las_path = peel::testing::temp_path("shares_b.las");
    const std::string ply = peel::testing::temp_path("shares_c.ply");
    peel::testing::write_file(npy, peel::testing::npy_file("<f8", "(700, 2)", false, 1, peel::testing::npy_rows(a, 2)));
    peel::testing::write_file(las_path, peel::testing::las_file(las));
    peel::testing::write_file(ply, peel::testing::ply_file(c, false));
    return {npy, las_path, ply};
}

}  // namespace

TEST_CASE("shares of NPY, LAS and binary PLY inputs read by record range join into the whole input") {
    const PointStream stream(headered_files(), 1024);  // small pieces: many per share
    const auto counts = stream.record_counts();
    REQUIRE(counts);
    REQUIRE(*counts == std::vector<std::uint64_t>{700, 500, 300});
    const std::vector<Point> all = all_points(stream);
    REQUIRE(all.size() == 1500);
    for (std::uint64_t ranks : {1u, 2u, 3u, 4u, 7u}) {
        std::vector<Point> joined;
        for (std::uint64_t r = 0; r < ranks; ++r) {
            const std::vector<Point> part = share_points(stream, 1500 * r / ranks, 1500 * (r + 1) / ranks);
            joined.insert(joined.end(), part.begin(), part.end());
        }
        INFO(ranks << " shares");
        CHECK(joined == all);
    }
    CHECK(share_points(stream, 650, 1250) == std::vector<Point>(all.begin() + 650, all.begin() + 1250));
    CHECK(share_points(stream, 0, std::numeric_limits<std::uint64_t>::max()) == all);
}

TEST_CASE("text inputs have no record counts: peel-mpi's ranks split them by bytes") {
    const std::string text = peel::testing::temp_path("shares_t.xy");
    peel::testing::write_file(text, "0 0\n1 0\n0 1\n");
    const std::vector<std::string> files = headered_files();
    CHECK_FALSE(PointStream({files[0], text}).record_counts());
    CHECK_FALSE(PointStream({text}).record_counts());
}

TEST_CASE("a bad record is reported by the share that holds it, with the file's record number") {
    std::vector<Point> points = peel::testing::scene("circles", 400, 5);
    std::vector<double> values = peel::testing::npy_rows(points, 2);
    values[2 * 350] = std::numeric_limits<double>::quiet_NaN();
    const std::string good = peel::testing::temp_path("shares_good.npy");
    const std::string bad = peel::testing::temp_path("shares_bad.npy");
    peel::testing::write_file(good, peel::testing::npy_file("<f8", "(400, 2)", false, 1, peel::testing::npy_rows(points, 2)));
    peel::testing::write_file(bad, peel::testing::npy_file("<f8", "(400, 2)", false, 1, values));
    const PointStream stream({good, bad}, 512);
    CHECK_NOTHROW(share_points(stream, 0, 700));  // the bad record is id 750
    std::string whole, share;
    try {
        all_points(stream);
    } catch (const peel::io::IoError& e) {
        whole = e.what();
    }
    try {
        share_points(stream, 700, 800);
    } catch (const peel::io::IoError& e) {
        share = e.what();
    }
    CHECK_FALSE(whole.empty());
    CHECK(share == whole);
    CHECK(share.find(":351:") != std::string::npos);
}

namespace {

using peel::io::InputPart;

// The line starts of text as the text reader breaks lines (LF, CRLF, CR; only LF without cr_breaks), and its end.
std::vector<std::uint64_t> line_starts(const std::string& text, bool cr_breaks) {
    std::vector<std::uint64_t> starts{0};
    for (std::size_t i = 0; i < text.size(); ++i) {
        const bool cr_alone = cr_breaks && text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n');
        if (text[i] == '\n' || cr_alone) starts.push_back(i + 1);
    }
    if (starts.back() != text.size()) starts.push_back(text.size());
    return starts;
}

// The points of n parts of the files, each placed after the ones before it as
// peel-mpi's exclusive scan places them, joined in part order; with the
// message of the first part that fails, if one does.
struct Parted {
    std::vector<Point> points;
    std::string error;
};

Parted parted(const std::vector<std::string>& files, int n, std::size_t piece_bytes) {
    std::vector<std::unique_ptr<InputPart>> parts;
    std::vector<std::vector<std::uint64_t>> counts;
    for (int k = 0; k < n; ++k) {
        parts.push_back(std::make_unique<InputPart>(files, k, n, piece_bytes));
        counts.push_back(parts.back()->count());
    }
    std::vector<std::uint64_t> totals(counts[0].size(), 0);
    for (const auto& c : counts)
        for (std::size_t i = 0; i < c.size(); ++i) totals[i] += c[i];
    Parted out;
    std::vector<std::uint64_t> before(totals.size(), 0);
    for (int k = 0; k < n; ++k) {
        const std::uint64_t points = parts[std::size_t(k)]->place(before, totals);
        for (std::size_t i = 0; i < before.size(); ++i) before[i] += counts[std::size_t(k)][i];
        const std::size_t had = out.points.size();
        try {
            parts[std::size_t(k)]->scan([&](std::span<const Point> chunk) { out.points.insert(out.points.end(), chunk.begin(), chunk.end()); });
        } catch (const peel::io::IoError& e) {
            out.error = e.what();
            return out;
        }
        INFO("part " << k << " of " << n);
        CHECK(out.points.size() - had == points);
    }
    return out;
}

// The points of scan(), or its message.
Parted scanned(const std::vector<std::string>& files) {
    Parted out;
    try {
        out.points = all_points(PointStream(files));
    } catch (const peel::io::IoError& e) {
        out.error = e.what();
    }
    return out;
}

// Checks that every split of the files into 1 to 9 parts (and pieces of a few bytes) reads as scan() does.
void check_parts(const std::vector<std::string>& files) {
    const Parted whole = scanned(files);
    for (int n = 1; n <= 9; ++n) {
        for (std::size_t piece_bytes : {std::size_t{64}, std::size_t{1} << 20}) {
            const Parted split = parted(files, n, piece_bytes);
            INFO(n << " parts, pieces of " << piece_bytes << " bytes");
            CHECK(split.error == whole.error);
            if (whole.error.empty()) CHECK(split.points == whole.points);
        }
    }
}

// A text scene of n points with comments, blank lines, a header, CRLF and CR breaks and no last line break.
std::string awkward_text(std::size_t n) {
    const std::vector<Point> points = peel::testing::scene("arcs", n, 17);
    std::string text = "\xEF\xBB\xBF# a comment first\n\n  x , y # the header\r\n";
    for (std::size_t k = 0; k < points.size(); ++k) {
        text += std::to_string(points[k].x) + (k % 3 ? " , " : "\t") + std::to_string(points[k].y);
        text += k % 7 == 0 ? " # a note" : "";
        text += k % 5 == 0 ? "\r\n" : k % 11 == 0 ? "\r" : "\n";
        if (k % 13 == 0) text += "\n   \n# between\n";
        if (k == n / 2) text += "# a long comment " + std::string(300, '=') + "\n";
    }
    text.pop_back();  // the last line has no line break
    return text;
}

// An ascii PLY file of the points, a face element after the vertices and blank lines among them.
std::string ascii_ply(const std::vector<Point>& points) {
    std::string text = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(points.size()) +
                       "\nproperty double x\nproperty double y\nproperty double z\nelement face 2\n"
                       "property list uchar int vertex_indices\nend_header\n";
    for (std::size_t k = 0; k < points.size(); ++k) {
        text += std::to_string(points[k].x) + " " + std::to_string(points[k].y) + " 0\n";
        if (k % 9 == 0) text += "\n";
    }
    return text + "3 0 1 2\n3 1 2 3\n";
}

}  // namespace

TEST_CASE("a line starts at or after a byte where the text reader starts one") {
    const std::string text = "ab\r\ncd\ref\n\n\r\r\ngh\rij";
    const std::string path = peel::testing::write_temp("parts_lines.xy", text);
    for (bool cr_breaks : {true, false}) {
        const std::vector<std::uint64_t> starts = line_starts(text, cr_breaks);
        for (std::uint64_t at = 0; at <= text.size() + 1; ++at) {
            std::uint64_t expected = text.size();
            for (std::uint64_t start : starts)
                if (start >= at) {
                    expected = start;
                    break;
                }
            INFO("at " << at << (cr_breaks ? " with" : " without") << " CR breaks");
            CHECK(peel::io::line_start_at_or_after(path, at, 0, text.size(), cr_breaks) == expected);
        }
    }
    CHECK(peel::io::line_start_at_or_after(path, 1, 4, text.size(), true) == 4);  // before the body: its start
    CHECK(peel::io::byte_part(10, 0, 4) == std::pair<std::uint64_t, std::uint64_t>{0, 2});
    CHECK(peel::io::byte_part(10, 3, 4) == std::pair<std::uint64_t, std::uint64_t>{7, 10});
    CHECK(peel::io::byte_part(std::numeric_limits<std::uint64_t>::max(), 2, 3).second == std::numeric_limits<std::uint64_t>::max());
}

TEST_CASE("text split into line-aligned parts reads as one file: comments, blank lines, CRLF, CR, no last break") {
    check_parts({peel::testing::write_temp("parts_awkward.csv", awkward_text(300))});
    check_parts({peel::testing::write_temp("parts_tiny.xy", "1 2\n3 4\n5 6")});  // 11 bytes: some of 9 parts hold no line
    check_parts({peel::testing::write_temp("parts_one.xy", "7 8")});
    check_parts({peel::testing::write_temp("parts_empty.xy", "")});
    check_parts({peel::testing::write_temp("parts_long.xy", "1 2\n" + std::string(5000, ' ') + "3 4\n5 6\n")});
}

TEST_CASE("ascii PLY, NPY, text and empty files in one sequence: ids continue as in scan()") {
    const std::vector<std::string> headered = headered_files();
    const std::string ply = peel::testing::write_temp("parts_ascii.ply", ascii_ply(peel::testing::scene("circles", 200, 8)));
    const std::string text = peel::testing::write_temp("parts_mixed.xy", awkward_text(150));
    const std::string empty = peel::testing::write_temp("parts_mixed_empty.xy", "");
    check_parts({headered[0], text, empty, ply, headered[1], text, headered[2]});
    check_parts({ply});
}

TEST_CASE("a bad line, a file without points or a short PLY body in one part is reported as scan() reports it") {
    std::string bad = awkward_text(200);
    bad.insert(bad.rfind('\n') - 30, "\n1.5 not-a-number\n");
    const std::string bad_text = peel::testing::write_temp("parts_bad.xy", bad);
    const std::string comments = peel::testing::write_temp("parts_comments.xy", "# nothing\n\n# here\r\n");
    const std::string header = peel::testing::write_temp("parts_header.xy", "x y\n# no point\n");
    std::string short_ply = ascii_ply(peel::testing::scene("circles", 50, 9));
    short_ply.resize(short_ply.rfind("3 1 2 3"));
    const std::string ply = peel::testing::write_temp("parts_short.ply", short_ply);
    std::string bad_vertex = ascii_ply(peel::testing::scene("circles", 60, 9));
    bad_vertex.insert(bad_vertex.find("end_header\n") + 300, " 9 9 9 9\n");
    const std::string vertex = peel::testing::write_temp("parts_vertex.ply", bad_vertex);
    const std::string good = headered_files()[0];
    for (const std::vector<std::string>& files : std::vector<std::vector<std::string>>{
             {bad_text}, {good, bad_text}, {good, comments, bad_text}, {header, good}, {good, ply}, {vertex, bad_text}}) {
        const Parted whole = scanned(files);
        INFO(files.size() << " files, the last " << files.back());
        REQUIRE_FALSE(whole.error.empty());
        check_parts(files);
    }
}
