// The .ply format: binary little endian, a vertex element (every input point,
// x and y as double) and an edge element (vertex1, vertex2: 0-based ids).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "write/writers_internal.hpp"

namespace peel::io::detail {

namespace {

// Appends the little-endian bytes of an arithmetic value.
template <class T>
char* put_le(char* at, T value) {
    std::memcpy(at, &value, sizeof value);
    if constexpr (std::endian::native == std::endian::big) std::reverse(at, at + sizeof value);
    return at + sizeof value;
}

// The header; ids are int unless some id exceeds INT32_MAX, then uint.
std::string header_of(std::size_t vertices, std::size_t edges, bool wide) {
    const std::string id = wide ? "uint" : "int";
    return "ply\nformat binary_little_endian 1.0\n"
           "comment peel: input points (vertex) and output edges (0-based vertex ids)\n"
           "element vertex " + std::to_string(vertices) + "\nproperty double x\nproperty double y\n"
           "element edge " + std::to_string(edges) + "\nproperty " + id + " vertex1\nproperty " + id +
           " vertex2\nend_header\n";
}

}  // namespace

// Header, then one 16-byte record per point and one 8-byte record per edge.
void write_ply(const std::string& path, std::span<const Point> points, const Reconstruction& result) {
    AtomicFile out(path);
    const bool wide = points.size() > std::size_t{0x7fffffff};
    out.write(header_of(points.size(), result.edges.size(), wide));
    char record[16];
    for (const Point& p : points) {
        put_le(put_le(record, p.x), p.y);
        out.write(std::string_view(record, 16));
    }
    for (const Edge& e : result.edges) {
        put_le(put_le(record, e.a), e.b);  // uint32 ids; as int they are the same bytes below 2^31
        out.write(std::string_view(record, 8));
    }
    out.commit();
}

}  // namespace peel::io::detail
