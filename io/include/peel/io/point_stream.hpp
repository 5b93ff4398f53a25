// Point files read a chunk at a time, for the streaming path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "peel/types.hpp"

namespace peel::io {

// Reads point files in order in chunks: NPY, LAS, text and binary PLY without
// list properties in bounded memory (a few tens of MB), other PLY files a
// whole file at a time. Ids continue across files.
class PointStream {
public:
    // piece_bytes: how much is read at a time (NPY rows, LAS and PLY records, text lines).
    explicit PointStream(std::vector<std::string> paths, std::size_t piece_bytes = std::size_t{32} << 20);

    // Calls visit with consecutive chunks of points. Throws IoError naming the file and line or record.
    void scan(const std::function<void(std::span<const Point>)>& visit) const;

    // Per file, its number of point records when every file gives it in its
    // header and is a regular file (NPY, LAS, binary PLY without list
    // properties); nothing otherwise (text and ascii PLY are counted by reading them).
    std::optional<std::vector<std::uint64_t>> record_counts() const;

    // Calls visit with the points of records [first, last) of the files taken
    // as one sequence, reading only those records (a rank's share); the same
    // errors as scan() for them (the record numbers are the file's). Needs record_counts().
    void scan_records(std::uint64_t first, std::uint64_t last,
                      const std::function<void(std::span<const Point>)>& visit) const;

    // The number of points: from the header where the format has one, else
    // from the file size at about 20 bytes a line.
    std::uint64_t estimated_points() const;

private:
    std::vector<std::string> paths_;
    std::size_t piece_bytes_;
};

// The first line start at or after byte `at` of a file's bytes [begin, end):
// begin when at <= begin, end when no line starts in [at, end), else just past
// a line break: LF, and where cr_breaks (text files) also CR alone and CRLF as one.
// A file split by bytes into parts gives each line to the part holding its
// first byte: part k is [start(k), start(k + 1)) of these starts.
std::uint64_t line_start_at_or_after(const std::string& path, std::uint64_t at, std::uint64_t begin, std::uint64_t end,
                                     bool cr_breaks);

// Bytes [first, last) of part k of n of total bytes: the parts split them evenly, in order.
std::pair<std::uint64_t, std::uint64_t> byte_part(std::uint64_t total, int k, int n);

// Part k of n of point files taken as one sequence of bytes (peel-mpi's
// ranks, where text or ascii PLY inputs give no record count): the bodies of
// text and ascii PLY files in line-aligned byte ranges (a line goes to the part
// holding its first byte), the records of NPY, LAS and binary PLY files whose
// first byte is the part's, and any other file (a pipe, an empty or unreadable
// file, a PLY file with lists in its vertices) whole, to the part holding its
// first byte. Once place() has the counts of the parts before it, scan() gives
// its points, and its errors with the file's line and record numbers, exactly
// as PointStream::scan() does for them.
class InputPart {
public:
    InputPart(std::vector<std::string> paths, int k, int n, std::size_t piece_bytes = std::size_t{32} << 20);
    ~InputPart();
    InputPart(const InputPart&) = delete;
    InputPart& operator=(const InputPart&) = delete;

    // Per file, the lines and the units of the part (two numbers a file):
    // text data lines, ascii PLY records (lines not blank), the points of other
    // files. Reads its bytes; never throws: from a file it cannot count on,
    // every file counts 0, and scan() throws that file's error.
    std::vector<std::uint64_t> count();

    // Places the part after the parts before it: before holds the sums of
    // their count()s, totals the sums over all parts. Returns its points.
    std::uint64_t place(std::span<const std::uint64_t> before, std::span<const std::uint64_t> totals);

    // Calls visit with the part's points in id order. Throws IoError as scan() does.
    void scan(const std::function<void(std::span<const Point>)>& visit) const;

private:
    struct File;
    std::vector<File> files_;
    std::size_t piece_bytes_;
};

// The coordinate reference system the inputs name, "" when none does: a LAS
// file's OGC WKT record (LASF_Projection 2112, as a VLR or a LAS 1.4 EVLR) or
// the EPSG code of its GeoTIFF keys (34735: ProjectedCSTypeGeoKey, else
// GeographicTypeGeoKey), or a PLY "comment crs TEXT" line (what peel writes
// with --crs). Throws IoError when two inputs name different ones.
std::string inputs_crs(const std::vector<std::string>& paths);

}  // namespace peel::io
