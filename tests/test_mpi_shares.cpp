// The record ranges peel-mpi's ranks read (PointStream::scan_records): for
// NPY, LAS and binary PLY inputs, taken as one sequence, every split into
// shares gives the points of scan() in order, and a bad record is reported
// with the file's record number by the share that holds it.
#include <cstdint>
#include <limits>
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

TEST_CASE("text inputs have no record counts: peel-mpi's ranks read them whole") {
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
