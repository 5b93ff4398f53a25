// Builders for binary point files (PLY, LAS, NPY) that tests write themselves.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "peel/types.hpp"

namespace peel::testing {

// Appends the bytes of an arithmetic value to out, little or big endian.
template <class T>
void put(std::string& out, T value, bool big = false) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (big) std::reverse(bytes, bytes + sizeof(T));  // tests run on little-endian hosts
    out.append(bytes, sizeof(T));
}

// A LAS file: version 1.minor, point data format, and what goes into it.
struct LasSpec {
    unsigned minor = 2;
    unsigned format = 0;
    std::size_t extra_bytes = 0;   // beyond the format's record length
    bool wide_count = false;       // 1.4: the 64-bit count only (legacy count 0)
    std::size_t padding = 0;       // bytes between the header (and VLRs) and the points
    bool laszip_vlr = false;       // a LASzip VLR ahead of the points
    // LASF_Projection VLRs (record id, body) after the LASzip one; with evlr, LAS 1.4 EVLRs after the points.
    std::vector<std::pair<std::uint16_t, std::string>> projection;
    bool evlr = false;
    double scale[2] = {0.01, 0.001};
    double offset[2] = {1000.5, -20.25};
    std::vector<std::int32_t> xs, ys;
};

// Record length of a LAS point data format without extra bytes.
std::size_t las_record_length(unsigned format);

// The bytes of a LAS file.
std::string las_file(const LasSpec& spec);

// The points a LAS reader must give for spec (X * scale + offset).
std::vector<Point> las_points(const LasSpec& spec);

// The bytes of a .npy file: header dict text, then values (double, stored as descr says).
std::string npy_file(const std::string& descr, const std::string& shape, bool fortran, unsigned major,
                     const std::vector<double>& values);

// Values of the points as rows of cols columns (z = i when cols is 3).
std::vector<double> npy_rows(const std::vector<Point>& points, std::size_t cols);

// A binary PLY of the points, x and y as doubles, nothing else.
std::string ply_file(const std::vector<Point>& points, bool big);

}  // namespace peel::testing
