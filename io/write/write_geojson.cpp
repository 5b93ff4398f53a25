// The .geojson format: a FeatureCollection of polygons, open curves and the isolated points.
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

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

// Writes the opening of a feature up to its coordinates, id and properties included.
template <class Out>
void begin_feature(Out& out, const Properties& p, std::string_view geometry_type) {
    out.write("{\"type\":\"Feature\",\"id\":");
    out.write_number(static_cast<unsigned long long>(p.id));
    out.write(",\"properties\":{\"kind\":\"");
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
    if (p.component) {
        out.write(",\"component\":");
        out.write_number(static_cast<unsigned long long>(*p.component));
    }
    out.write("},\"geometry\":{\"type\":\"");
    out.write(geometry_type);
    out.write("\",\"coordinates\":");
}

// The rings of a polygon, closed: "[[[x,y],...],[...]]".
template <class Rings>
void write_rings(TextBuffer& out, const Rings& rings, std::span<const Point> points) {
    out.write("[");
    bool first = true;
    for (const auto& ring : rings) {
        if (!std::exchange(first, false)) out.write(",");
        write_coords(out, ring, points, kPositions, true);
    }
    out.write("]");
}

}  // namespace

Properties shape_properties(const Polygon& shape, std::span<const Point> points, const Curves& curves,
                            std::size_t id) {
    const CurveInfo& outer = curves.info[shape.outer];
    const double length = curve_length(curves, shape.outer, points);
    if (outer.kind == CurveKind::open) {
        const bool loop = is_loop(curves, shape.outer);
        const double area = loop ? 0.5 * std::abs(signed_area2(curves, shape.outer, points)) : 0.0;
        return {loop ? "loop" : "open", id, outer.count, length, area, std::nullopt, outer.component};
    }
    Properties p{"polygon", id, outer.count, length, std::abs(signed_area2(curves, shape.outer, points)),
                 shape.holes.size(), outer.component};
    for (std::size_t hole : shape.holes) {
        p.points += curves.info[hole].count;
        p.length += curve_length(curves, hole, points);
        p.area -= std::abs(signed_area2(curves, hole, points));
    }
    p.area *= 0.5;
    return p;
}

Properties face_properties(const Face& face, std::span<const Point> points, std::size_t id) {
    Properties p{"face", id, face.shell.size(), path_length(face.shell, points, true),
                 std::abs(ring_area2(face.shell, points)), face.holes.size(), face.component};
    for (const std::vector<PointId>& hole : face.holes) {
        p.points += hole.size();
        p.length += path_length(hole, points, true);
        p.area -= std::abs(ring_area2(hole, points));
    }
    p.area *= 0.5;
    return p;
}

// Writes one Polygon feature (rings closed) or one LineString feature.
void write_geojson_shape(TextBuffer& out, const Polygon& shape, std::span<const Point> points, const Curves& curves,
                         std::size_t id) {
    const Properties p = shape_properties(shape, points, curves, id);
    if (curves.info[shape.outer].kind == CurveKind::open) {
        begin_feature(out, p, "LineString");
        write_coords(out, curves.vertices(shape.outer), points, kPositions, false);
        out.write("}}");
        return;
    }
    begin_feature(out, p, "Polygon");
    std::vector<std::span<const PointId>> rings{curves.vertices(shape.outer)};
    for (std::size_t hole : shape.holes) rings.push_back(curves.vertices(hole));
    write_rings(out, rings, points);
    out.write("}}");
}

void write_geojson_face(TextBuffer& out, const Face& face, std::span<const Point> points, std::size_t id) {
    begin_feature(out, face_properties(face, points, id), "Polygon");
    std::vector<std::span<const PointId>> rings{face.shell};
    for (const std::vector<PointId>& hole : face.holes) rings.push_back(hole);
    write_rings(out, rings, points);
    out.write("}}");
}

void write_geojson_multipoint(AtomicFile& out, const Properties& p, const PointBatches& batches) {
    begin_feature(out, p, "MultiPoint");
    write_point_batches(out, kPositions, batches);
    out.write("}}");
}

// Each feature between its separators: first_before (or before) ahead of it, after behind it.
std::size_t write_geojson_features(AtomicFile& out, std::span<const Point> points, const Reconstruction& result,
                                   const FeatureSeparators& sep) {
    const std::vector<Polygon> shapes = shapes_in_curve_order(result.curves);
    const FeatureIds ids{result.curves.size(), result.isolated.size(), result.faces.size()};
    const auto weight = [&](std::size_t k) { return shape_vertices(shapes[k], result.curves); };
    write_formatted(out, shapes.size(), weight, [&](std::size_t k, TextBuffer& text) {
        text.write(k == 0 ? sep.first_before : sep.before);
        write_geojson_shape(text, shapes[k], points, result.curves, shapes[k].outer);
        text.write(sep.after);
    });
    std::size_t written = shapes.size();
    const auto face_weight = [&](std::size_t k) { return result.faces[k].shell.size(); };
    write_formatted(out, result.faces.size(), face_weight, [&](std::size_t k, TextBuffer& text) {
        text.write(written + k == 0 ? sep.first_before : sep.before);
        write_geojson_face(text, result.faces[k], points, ids.face_id(k));
        text.write(sep.after);
    });
    written += result.faces.size();
    const auto multipoint = [&](std::string_view kind, std::size_t id, std::span<const PointId> members) {
        if (members.empty()) return;
        out.write(written++ == 0 ? sep.first_before : sep.before);
        write_geojson_multipoint(out, Properties{kind, id, members.size(), 0.0, 0.0, std::nullopt, std::nullopt},
                                 batches_of(members, points));
        out.write(sep.after);
    };
    multipoint("isolated", ids.isolated_id(), result.isolated);
    multipoint("junction", ids.junctions_id(), result.junctions);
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
    } catch (const InvalidOption& e) {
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
        throw InvalidOption("--crs", crs, "it has no authority and code, by which GeoJSON names a CRS",
                            "--crs: GeoJSON names a CRS by authority and code, and \"" + crs +
                                "\" has none; write .gpkg or .fgb, which carry any CRS");
    return urn;
}

}  // namespace peel::io
