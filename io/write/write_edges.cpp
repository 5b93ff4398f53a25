// The .edges format: one "i j" line per final edge, 0-based input ids; and the streaming writer.
#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "peel/io/writers.hpp"
#include "write/writers_internal.hpp"

namespace peel::io::detail {

// "<prefix>a b\n" per edge, ids counted from base, formatted a block at a time:
// four buffered writes an edge took more time than the rest of the writer.
void write_id_pair_lines(AtomicFile& out, std::span<const Edge> edges, std::string_view prefix, PointId base) {
    constexpr std::size_t kBlock = 1024;
    // A line: the prefix, two ids of at most 10 digits (base added), a space and a line break.
    std::string text(kBlock * (prefix.size() + 22), '\0');
    for (std::size_t begin = 0; begin < edges.size(); begin += kBlock) {
        char* at = text.data();
        for (const Edge& e : edges.subspan(begin, std::min(kBlock, edges.size() - begin))) {
            at = std::copy(prefix.begin(), prefix.end(), at);
            at = std::to_chars(at, at + 11, std::uint64_t{e.a} + base).ptr;
            *at++ = ' ';
            at = std::to_chars(at, at + 11, std::uint64_t{e.b} + base).ptr;
            *at++ = '\n';
        }
        out.write(std::string_view(text.data(), static_cast<std::size_t>(at - text.data())));
    }
}

// "a b\n" per edge, as stored (a < b, sorted).
void write_edge_lines(AtomicFile& out, std::span<const Edge> edges) { write_id_pair_lines(out, edges, "", 0); }

// The final edges and nothing else.
void write_edges_format(const std::string& path, const Reconstruction& result) {
    AtomicFile out(path);
    write_edge_lines(out, result.edges);
    out.commit();
}

}  // namespace peel::io::detail

namespace peel::io {

// A .ply starts with a placeholder header of the final header's length.
StreamWriter::StreamWriter(std::string path, Format format) : file_(std::move(path)), format_(format) {
    if (format_ == Format::ply) file_.write(detail::ply_header(0, 0, false));
}

// The points go before every edge: a point after an edge is a caller's bug.
void StreamWriter::write_points(std::span<const Point> points) {
    if (edges_begun_ && !points.empty()) throw std::logic_error("StreamWriter: points after edges");
    if (format_ == Format::obj) detail::write_obj_vertices(file_, points);
    if (format_ == Format::ply) detail::write_ply_vertices(file_, points);
    points_ += points.size();
}

// The edges in the format's form; the point count is final from here on.
void StreamWriter::write_edges(std::span<const Edge> edges) {
    edges_begun_ = true;
    if (format_ == Format::obj) detail::write_obj_lines(file_, edges);
    else if (format_ == Format::ply) detail::write_ply_edges(file_, edges);
    else detail::write_edge_lines(file_, edges);
    edges_ += edges.size();
}

// A .ply gets its real header over the placeholder: the id width follows from the
// point count (the records are the same bytes as int or uint, so only the header says it).
void StreamWriter::commit() {
    if (format_ == Format::ply) file_.overwrite(0, detail::ply_header(points_, edges_, detail::ply_wide_ids(points_)));
    file_.commit();
}

}  // namespace peel::io
