// The .ply format: binary little endian, a vertex element (every input point,
// x, y and z = 0 as double: 3-D tools such as Open3D, CloudCompare and MeshLab
// take x, y, z for granted) and an edge element (vertex1, vertex2: 0-based ids).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "write/writers_internal.hpp"

namespace peel::io::detail {

namespace {

// Characters the header leaves each count: the digits of the largest 64-bit count.
constexpr std::size_t kCountDigits = 20;

// Appends the little-endian bytes of an arithmetic value.
template <class T>
char* put_le(char* at, T value) {
    std::memcpy(at, &value, sizeof value);
    if constexpr (std::endian::native == std::endian::big) std::reverse(at, at + sizeof value);
    return at + sizeof value;
}

}  // namespace

// uint from 2^31 points on, as the .ply writer has always done.
bool ply_wide_ids(std::uint64_t vertices) { return vertices > std::uint64_t{0x7fffffff}; }

// The header, of one length whatever the counts and the id width.
std::string ply_header(std::uint64_t vertices, std::uint64_t edges, bool wide_ids, const std::string& crs) {
    const std::string v = std::to_string(vertices), e = std::to_string(edges);
    const std::string id = wide_ids ? "uint" : "int";
    // The comment line ends in the spaces the counts (short of 20 digits each) and "int"
    // (twice one short of "uint") leave: the streaming writer reserves the header before
    // it knows the counts, and writes it over the reservation at the end.
    const std::size_t pad = 2 * kCountDigits - v.size() - e.size() + 2 * (4 - id.size());
    return "ply\nformat binary_little_endian 1.0\n"
           "comment peel: input points (vertex) and output edges (0-based vertex ids)" + std::string(pad, ' ') +
           (crs.empty() ? "" : "\ncomment crs " + crs) + "\nelement vertex " + v + "\nproperty double x\nproperty double y\nproperty double z\n"
           "element edge " + e + "\nproperty " + id + " vertex1\nproperty " + id + " vertex2\nend_header\n";
}

// x, y and z = 0 as little-endian doubles: 24 bytes per point, formatted a block at a time.
void write_ply_vertices(AtomicFile& out, std::span<const Point> points) {
    constexpr std::size_t kRecord = 24, kBlock = 4096;
    char block[kRecord * kBlock];
    for (std::size_t begin = 0; begin < points.size(); begin += kBlock) {
        const std::size_t n = std::min(kBlock, points.size() - begin);
        char* at = block;
        for (std::size_t i = 0; i < n; ++i) at = put_le(put_le(put_le(at, points[begin + i].x), points[begin + i].y), 0.0);
        out.write(std::string_view(block, n * kRecord));
    }
}

// a, b as little-endian 32-bit ids: 8 bytes per edge (as int they are the same bytes below 2^31).
void write_ply_edges(AtomicFile& out, std::span<const Edge> edges) {
    char record[8];
    for (const Edge& e : edges) {
        put_le(put_le(record, e.a), e.b);
        out.write(std::string_view(record, 8));
    }
}

// Header, then one 24-byte record per point and one 8-byte record per edge.
void write_ply(const std::string& path, std::span<const Point> points, const Reconstruction& result,
               const std::string& crs) {
    AtomicFile out(path);
    out.write(ply_header(points.size(), result.edges.size(), ply_wide_ids(points.size()), crs));
    write_ply_vertices(out, points);
    write_ply_edges(out, result.edges);
    out.commit();
}

}  // namespace peel::io::detail
