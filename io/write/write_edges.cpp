// The .edges format: one "i j" line per final edge, 0-based input ids; and the streaming writer.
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

StreamWriter::StreamWriter(std::string path, Format format) : file_(std::move(path)), format_(format) {}

void StreamWriter::write_points(std::span<const Point> points) {
    if (format_ == Format::obj) detail::write_obj_vertices(file_, points);
}

void StreamWriter::write_edges(std::span<const Edge> edges) {
    if (format_ == Format::obj) detail::write_obj_lines(file_, edges);
    else detail::write_edge_lines(file_, edges);
}

void StreamWriter::commit() { file_.commit(); }

}  // namespace peel::io
