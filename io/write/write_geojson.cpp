// The .geojson format: a FeatureCollection of polygons, open curves and the isolated points.
#include <cmath>
#include <optional>

#include "peel/io/error.hpp"
#include "peel/io/gis.hpp"
#include "write/writers_internal.hpp"

namespace peel::io::detail {

namespace {

// A GeoJSON position list: "[[x,y],[x,y],...]".
constexpr CoordStyle kPositions{"[", "[", ",", "]", ",", "]"};

// Writes a JSON number, or null when it is not finite (JSON has no inf or nan).
template <class Out>
void write_json_number(Out& out, double value) {
    if (std::isfinite(value))
        out.write_number(value);
    else
        out.write("null");
}

// Writes the opening of a feature up to its coordinates, properties included.
template <class Out>
void begin_feature(Out& out, const Properties& p, std::string_view geometry_type) {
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

}  // namespace

Properties shape_properties(const Polygon& shape, std::span<const Point> points, const Curves& curves) {
    if (curves.info[shape.outer].kind == CurveKind::open)
        return {"open", curves.info[shape.outer].count, curve_length(curves, shape.outer, points), 0.0, std::nullopt};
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

// Writes one Polygon feature (rings closed) or one LineString feature.
void write_geojson_shape(TextBuffer& out, const Polygon& shape, std::span<const Point> points, const Curves& curves) {
    const Properties p = shape_properties(shape, points, curves);
    if (curves.info[shape.outer].kind == CurveKind::open) {
        begin_feature(out, p, "LineString");
        write_coords(out, curves.vertices(shape.outer), points, kPositions, false);
        out.write("}}");
        return;
    }
    begin_feature(out, p, "Polygon");
    out.write("[");
    write_coords(out, curves.vertices(shape.outer), points, kPositions, true);
    for (std::size_t hole : shape.holes) {
        out.write(",");
        write_coords(out, curves.vertices(hole), points, kPositions, true);
    }
    out.write("]}}");
}


void write_geojson_multipoint(AtomicFile& out, std::size_t count, const PointBatches& batches) {
    begin_feature(out, Properties{"isolated", count, 0.0, 0.0, std::nullopt}, "MultiPoint");
    write_point_batches(out, kPositions, batches);
    out.write("}}");
}

// Each feature between its separators: first_before (or before) ahead of it, after behind it.
std::size_t write_geojson_features(AtomicFile& out, std::span<const Point> points, const Reconstruction& result,
                                   const FeatureSeparators& sep) {
    const std::vector<Polygon> shapes = shapes_in_curve_order(result.curves);
    const auto weight = [&](std::size_t k) { return shape_vertices(shapes[k], result.curves); };
    write_formatted(out, shapes.size(), weight, [&](std::size_t k, TextBuffer& text) {
        text.write(k == 0 ? sep.first_before : sep.before);
        write_geojson_shape(text, shapes[k], points, result.curves);
        text.write(sep.after);
    });
    std::size_t written = shapes.size();
    if (!result.isolated.empty()) {
        out.write(written++ == 0 ? sep.first_before : sep.before);
        write_geojson_multipoint(out, result.isolated.size(), batches_of(result.isolated, points));
        out.write(sep.after);
    }
    return written;
}

// Features in curve order, one per line, then the MultiPoint of the isolated points.
void write_geojson(const std::string& path, std::span<const Point> points, const Reconstruction& result,
                   std::string_view head) {
    AtomicFile out(path);
    out.write(head);
    out.write(geojson_tail(write_geojson_features(out, points, result, kGeojsonSeparators)));
    out.commit();
}

// RFC 7946 dropped "crs" (coordinates are WGS 84), so it is written only when
// asked for, in the 2008 form GDAL and QGIS read: a named CRS by its URN.
std::string geojson_head(const std::string& path, const std::string& crs) {
    if (crs.empty()) return std::string(kGeojsonHead);
    std::string urn;
    try {
        urn = geojson_crs_urn(crs);
    } catch (const std::invalid_argument& e) {
        throw IoError(path, 0, e.what());
    }
    return "{\"type\":\"FeatureCollection\",\"crs\":{\"type\":\"name\",\"properties\":{\"name\":\"" + urn +
           "\"}},\"features\":[";
}

}  // namespace peel::io::detail

namespace peel::io {

std::string geojson_crs_urn(const std::string& crs) {
    std::string urn = read_crs(crs).urn;
    if (urn.empty())
        throw std::invalid_argument("--crs: GeoJSON names a CRS by authority and code, and \"" + crs +
                                    "\" has none; write .gpkg or .fgb, which carry any CRS");
    return urn;
}

}  // namespace peel::io
