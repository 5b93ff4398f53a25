// The .wkt format: one POLYGON, LINESTRING or MULTIPOINT geometry per line.
#include "write/writers_internal.hpp"

namespace peel::io::detail {

namespace {

// A ring or line string: "(x y, x y, ...)".
constexpr CoordStyle kRing{"(", "", " ", "", ", ", ")"};
// The points of a MULTIPOINT: "((x y), (x y), ...)".
constexpr CoordStyle kMultiPoint{"(", "(", " ", ")", ", ", ")"};

}  // namespace

void write_wkt_shape(TextBuffer& out, const Polygon& shape, std::span<const Point> points, const Curves& curves) {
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

void write_wkt_face(TextBuffer& out, const Face& face, std::span<const Point> points) {
    out.write("POLYGON (");
    write_coords(out, face.shell, points, kRing, true);
    for (const std::vector<PointId>& hole : face.holes) {
        out.write(", ");
        write_coords(out, hole, points, kRing, true);
    }
    out.write(")\n");
}

void write_wkt_multipoint(AtomicFile& out, const PointBatches& batches) {
    out.write("MULTIPOINT ");
    write_point_batches(out, kMultiPoint, batches);
    out.write("\n");
}

// Shapes in curve order, the faces, then one MULTIPOINT of the isolated points if any.
void write_wkt(const std::string& path, std::span<const Point> points, const Reconstruction& result) {
    AtomicFile out(path);
    const std::vector<Polygon> shapes = shapes_in_curve_order(result.curves);
    write_formatted(out, shapes.size(), [&](std::size_t k) { return shape_vertices(shapes[k], result.curves); },
                    [&](std::size_t k, TextBuffer& text) { write_wkt_shape(text, shapes[k], points, result.curves); });
    write_formatted(out, result.faces.size(), [&](std::size_t k) { return result.faces[k].shell.size(); },
                    [&](std::size_t k, TextBuffer& text) { write_wkt_face(text, result.faces[k], points); });
    if (!result.isolated.empty()) write_wkt_multipoint(out, batches_of(result.isolated, points));
    out.commit();
}

}  // namespace peel::io::detail
