// The .geojson format: a FeatureCollection of polygons, open curves and the isolated points.
#include <cmath>
#include <optional>

#include "write/writers_internal.hpp"

namespace peel::io::detail {

namespace {

// A GeoJSON position list: "[[x,y],[x,y],...]".
constexpr CoordStyle kPositions{"[", "[", ",", "]", ",", "]"};

// What the properties object of one feature says.
struct Properties {
    std::string_view kind;
    std::size_t points = 0;
    double length = 0.0;
    double area = 0.0;
    std::optional<std::size_t> holes;  // polygons only
};

// Writes a JSON number, or null when it is not finite (JSON has no inf or nan).
void write_json_number(AtomicFile& out, double value) {
    if (std::isfinite(value))
        out.write_number(value);
    else
        out.write("null");
}

// Writes the opening of a feature up to its coordinates, properties included.
void begin_feature(AtomicFile& out, const Properties& p, std::string_view geometry_type) {
    out.write("{\"type\":\"Feature\",\"properties\":{\"kind\":\"");
    out.write(p.kind);
    out.write("\",\"points\":");
    out.write_number(static_cast<unsigned long long>(p.points));
    out.write(",\"length\":");
    write_json_number(out, p.length);
    out.write(",\"area\":");
    write_json_number(out, p.area);
    if (p.holes) {
        out.write(",\"holes\":");
        out.write_number(static_cast<unsigned long long>(*p.holes));
    }
    out.write("},\"geometry\":{\"type\":\"");
    out.write(geometry_type);
    out.write("\",\"coordinates\":");
}

// Vertex count, perimeter and area (outer minus holes) of a polygon.
Properties polygon_properties(const Polygon& shape, std::span<const Point> points, const Curves& curves) {
    Properties p{"polygon", curves.info[shape.outer].count, curve_length(curves, shape.outer, points),
                 std::abs(signed_area2(curves, shape.outer, points)), shape.holes.size()};
    for (std::size_t hole : shape.holes) {
        p.points += curves.info[hole].count;
        p.length += curve_length(curves, hole, points);
        p.area -= std::abs(signed_area2(curves, hole, points));
    }
    p.area *= 0.5;
    return p;
}

}  // namespace

// Writes one Polygon feature (rings closed) or one LineString feature.
void write_geojson_shape(AtomicFile& out, const Polygon& shape, std::span<const Point> points, const Curves& curves) {
    if (curves.info[shape.outer].kind == CurveKind::open) {
        const Properties p{"open", curves.info[shape.outer].count, curve_length(curves, shape.outer, points), 0.0,
                           std::nullopt};
        begin_feature(out, p, "LineString");
        write_coords(out, curves.vertices(shape.outer), points, kPositions, false);
        out.write("}}");
        return;
    }
    begin_feature(out, polygon_properties(shape, points, curves), "Polygon");
    out.write("[");
    write_coords(out, curves.vertices(shape.outer), points, kPositions, true);
    for (std::size_t hole : shape.holes) {
        out.write(",");
        write_coords(out, curves.vertices(hole), points, kPositions, true);
    }
    out.write("]}}");
}

namespace {

// Writes the MultiPoint feature of all isolated points.
void write_isolated(AtomicFile& out, std::span<const PointId> isolated, std::span<const Point> points) {
    begin_feature(out, Properties{"isolated", isolated.size(), 0.0, 0.0, std::nullopt}, "MultiPoint");
    write_coords(out, isolated, points, kPositions, false);
    out.write("}}");
}

}  // namespace

void write_geojson_multipoint(AtomicFile& out, std::size_t count, const PointBatches& batches) {
    begin_feature(out, Properties{"isolated", count, 0.0, 0.0, std::nullopt}, "MultiPoint");
    out.write(kPositions.open);
    bool first = true;
    batches([&](std::span<const Point> xy) {
        for (const Point& p : xy) {
            if (!first) out.write(kPositions.point_sep);
            first = false;
            out.write(kPositions.point_open);
            write_xy(out, p, kPositions.coord_sep);
            out.write(kPositions.point_close);
        }
    });
    out.write(kPositions.close);
    out.write("}}");
}

// Each feature between its separators: first_before (or before) ahead of it, after behind it.
std::size_t write_geojson_features(AtomicFile& out, std::span<const Point> points, const Reconstruction& result,
                                   const FeatureSeparators& sep) {
    std::size_t written = 0;
    // Opens the next feature.
    auto next_feature = [&] { out.write(written++ == 0 ? sep.first_before : sep.before); };
    for (const Polygon& shape : shapes_in_curve_order(result.curves)) {
        next_feature();
        write_geojson_shape(out, shape, points, result.curves);
        out.write(sep.after);
    }
    if (!result.isolated.empty()) {
        next_feature();
        write_isolated(out, result.isolated, points);
        out.write(sep.after);
    }
    return written;
}

// Features in curve order, one per line, then the MultiPoint of the isolated points.
void write_geojson(const std::string& path, std::span<const Point> points, const Reconstruction& result) {
    AtomicFile out(path);
    out.write("{\"type\":\"FeatureCollection\",\"features\":[");
    const std::size_t written = write_geojson_features(out, points, result, {"\n", ",\n", ""});
    out.write(written == 0 ? "]}\n" : "\n]}\n");
    out.commit();
}

}  // namespace peel::io::detail
