// The .edges format: one "i j" line per final edge, 0-based input ids; and the streaming writer.
#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <vector>

#include <tbb/parallel_for.h>

#include "peel/io/writers.hpp"
#include "write/writers_internal.hpp"

namespace peel::io::detail {

namespace {

// Formats "<prefix>a b\n" for each edge into text (replacing it).
void format_id_pair_lines(std::span<const Edge> edges, std::string_view prefix, PointId base, std::string& text) {
    // A line: the prefix, two ids of at most 10 digits (base added), a space and a line break.
    text.resize(edges.size() * (prefix.size() + 22));
    char* at = text.data();
    for (const Edge& e : edges) {
        at = std::copy(prefix.begin(), prefix.end(), at);
        at = std::to_chars(at, at + 11, std::uint64_t{e.a} + base).ptr;
        *at++ = ' ';
        at = std::to_chars(at, at + 11, std::uint64_t{e.b} + base).ptr;
        *at++ = '\n';
    }
    text.resize(static_cast<std::size_t>(at - text.data()));
}

}  // namespace

// "<prefix>a b\n" per edge, ids counted from base: blocks of edges are
// formatted in parallel, a few at a time, and written in order (formatting
// is most of a text writer's time; a buffered write an edge was slower still).
void write_id_pair_lines(AtomicFile& out, std::span<const Edge> edges, std::string_view prefix, PointId base) {
    constexpr std::size_t kBlock = 8192, kBlocksAtOnce = 8;
    std::vector<std::string> text(kBlocksAtOnce);
    for (std::size_t begin = 0; begin < edges.size(); begin += kBlock * kBlocksAtOnce) {
        const std::span<const Edge> group = edges.subspan(begin, std::min(kBlock * kBlocksAtOnce, edges.size() - begin));
        const std::size_t blocks = (group.size() + kBlock - 1) / kBlock;
        const auto format = [&](std::size_t k) {
            format_id_pair_lines(group.subspan(k * kBlock, std::min(kBlock, group.size() - k * kBlock)), prefix, base, text[k]);
        };
        if (blocks == 1) format(0);
        else tbb::parallel_for(std::size_t{0}, blocks, format);
        for (std::size_t k = 0; k < blocks; ++k) out.write(text[k]);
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
// It alone rewrites bytes: a direct output (a pipe) gets it through a spool in spool_dir.
StreamWriter::StreamWriter(std::string path, Format format, const std::string& spool_dir, std::string crs)
    : file_(std::move(path), format == Format::ply, spool_dir), format_(format), crs_(std::move(crs)) {
    if (format_ == Format::ply) file_.write(detail::ply_header(0, 0, false, crs_));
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
    if (format_ == Format::ply)
        file_.overwrite(0, detail::ply_header(points_, edges_, detail::ply_wide_ids(points_), crs_));
    file_.commit();
}

}  // namespace peel::io
