// The .obj format: every input point as "v x y 0", then every output edge as "l i j" (1-based).
#include "write/writers_internal.hpp"

namespace peel::io::detail {

// "v x y 0" per point.
void write_obj_vertices(AtomicFile& out, std::span<const Point> points) {
    for (const Point& p : points) {
        out.write("v ");
        write_xy(out, p, " ");
        out.write(" 0\n");
    }
}

// "l i j" per edge: vertex k is input point k-1, so the ids plus one.
void write_obj_lines(AtomicFile& out, std::span<const Edge> edges) { write_id_pair_lines(out, edges, "l ", 1); }

// The points, then the edges.
void write_obj(const std::string& path, std::span<const Point> points, const Reconstruction& result) {
    AtomicFile out(path);
    write_obj_vertices(out, points);
    write_obj_lines(out, result.edges);
    out.commit();
}

}  // namespace peel::io::detail
