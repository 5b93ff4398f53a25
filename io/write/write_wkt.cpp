// The .wkt format: one POLYGON, LINESTRING or MULTIPOINT geometry per line.
#include "write/writers_internal.hpp"

namespace peel::io::detail {

namespace {

// A ring or line string: "(x y, x y, ...)".
constexpr CoordStyle kRing{"(", "", " ", "", ", ", ")"};
// The points of a MULTIPOINT: "((x y), (x y), ...)".
constexpr CoordStyle kMultiPoint{"(", "(", " ", ")", ", ", ")"};

// Writes one polygon (outer ring, then its holes) or one open curve.
void write_shape(AtomicFile& out, const Polygon& shape, std::span<const Point> points, const Curves& curves) {
    if (curves.info[shape.outer].kind == CurveKind::open) {
        out.write("LINESTRING ");
        write_coords(out, curves.vertices(shape.outer), points, kRing, false);
        out.write("\n");
        return;
    }
    out.write("POLYGON (");
    write_coords(out, curves.vertices(shape.outer), points, kRing, true);
    for (std::size_t hole : shape.holes) {
        out.write(", ");
        write_coords(out, curves.vertices(hole), points, kRing, true);
    }
    out.write(")\n");
}

}  // namespace

// Shapes in curve order, then one MULTIPOINT of the isolated points if any.
void write_wkt(const std::string& path, std::span<const Point> points, const Reconstruction& result) {
    AtomicFile out(path);
    for (const Polygon& shape : shapes_in_curve_order(result.curves)) write_shape(out, shape, points, result.curves);
    if (!result.isolated.empty()) {
        out.write("MULTIPOINT ");
        write_coords(out, result.isolated, points, kMultiPoint, false);
        out.write("\n");
    }
    out.commit();
}

}  // namespace peel::io::detail
