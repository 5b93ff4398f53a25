// The .edges format: one "i j" line per final edge, 0-based input ids; and the streaming writer.
#include <stdexcept>

#include "peel/io/writers.hpp"
#include "write/writers_internal.hpp"

namespace peel::io::detail {

// "a b\n" per edge, as stored (a < b, sorted).
void write_edge_lines(AtomicFile& out, std::span<const Edge> edges) {
    for (const Edge& e : edges) {
        out.write_number(static_cast<unsigned long long>(e.a));
        out.write(" ");
        out.write_number(static_cast<unsigned long long>(e.b));
        out.write("\n");
    }
}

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
