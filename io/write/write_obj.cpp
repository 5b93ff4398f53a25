// The .obj format: every input point as "v x y 0", then every output edge as "l i j" (1-based).
#include "write/writers_internal.hpp"

namespace peel::io::detail {

// Vertex k is input point k-1, so "l" lines are the output ids plus one.
void write_obj(const std::string& path, std::span<const Point> points, const Reconstruction& result) {
    AtomicFile out(path);
    for (const Point& p : points) {
        out.write("v ");
        write_xy(out, p, " ");
        out.write(" 0\n");
    }
    for (const Edge& e : result.edges) {
        out.write("l ");
        out.write_number(static_cast<unsigned long long>(e.a) + 1);
        out.write(" ");
        out.write_number(static_cast<unsigned long long>(e.b) + 1);
        out.write("\n");
    }
    out.commit();
}

}  // namespace peel::io::detail
