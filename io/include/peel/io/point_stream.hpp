// Point files read a chunk at a time, for the streaming path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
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

// The coordinate reference system the inputs name, "" when none does: a LAS
// file's OGC WKT record (LASF_Projection 2112, as a VLR or a LAS 1.4 EVLR) or
// the EPSG code of its GeoTIFF keys (34735: ProjectedCSTypeGeoKey, else
// GeographicTypeGeoKey), or a PLY "comment crs TEXT" line (what peel writes
// with --crs). Throws IoError when two inputs name different ones.
std::string inputs_crs(const std::vector<std::string>& paths);

}  // namespace peel::io
