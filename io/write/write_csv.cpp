// The .csv format: one row per curve vertex, then one per isolated point.
#include "write/writers_internal.hpp"

namespace peel::io::detail {

namespace {

// The kind column of curve c.
std::string_view kind_of(const Curves& curves, std::size_t c) {
    if (curves.info[c].kind == CurveKind::open) return "open";
    return is_hole(curves, c) ? "hole" : "outer";
}

// Writes one row: curve,kind,order,point,x,y.
void write_row(AtomicFile& out, std::size_t curve, std::string_view kind, std::size_t order, PointId id,
               std::span<const Point> points) {
    out.write_number(static_cast<unsigned long long>(curve));
    out.write(",");
    out.write(kind);
    out.write(",");
    out.write_number(static_cast<unsigned long long>(order));
    out.write(",");
    out.write_number(static_cast<unsigned long long>(id));
    out.write(",");
    write_xy(out, points[id], ",");
    out.write("\n");
}

}  // namespace

// Header, curve vertices in curve order, then the isolated points as one-point curves.
void write_csv(const std::string& path, std::span<const Point> points, const Reconstruction& result) {
    AtomicFile out(path);
    out.write("curve,kind,order,point,x,y\n");
    const Curves& curves = result.curves;
    for (std::size_t c = 0; c < curves.size(); ++c) {
        const auto ids = curves.vertices(c);
        for (std::size_t i = 0; i < ids.size(); ++i) write_row(out, c, kind_of(curves, c), i, ids[i], points);
    }
    for (std::size_t k = 0; k < result.isolated.size(); ++k)
        write_row(out, curves.size() + k, "isolated", 0, result.isolated[k], points);
    out.commit();
}

}  // namespace peel::io::detail
