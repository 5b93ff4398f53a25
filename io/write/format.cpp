// Output format names, the write_result dispatch, and helpers shared by the writers.
#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cctype>
#include <utility>

#include <tbb/parallel_for.h>

#include "peel/io/error.hpp"
#include "peel/io/writers.hpp"
#include "gis/ogr_output.hpp"
#include "write/raster.hpp"
#include "write/writers_internal.hpp"

namespace peel::io {

namespace {

// Every accepted format name with the format it selects; the first of each is canonical,
// and the canonical names are in the order formats() (the help texts) lists them.
constexpr std::array<std::pair<std::string_view, Format>, 15> kNames{{
    {"edges", Format::edges},
    {"geojson", Format::geojson},
    {"json", Format::geojson},
    {"geojsonl", Format::geojsonl},
    {"wkt", Format::wkt},
    {"csv", Format::csv},
    {"svg", Format::svg},
    {"png", Format::png},
    {"obj", Format::obj},
    {"ply", Format::ply},
    {"gpkg", Format::gpkg},
    {"shp", Format::shp},
    {"fgb", Format::fgb},
    {"flatgeobuf", Format::fgb},
    {"ogr", Format::ogr},
}};

constexpr std::string_view kOgrPrefix = "ogr:";

// s in lower case (format names and extensions match case-insensitively).
std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

// Throws unless every point id the result mentions indexes points.
void check_ids(const std::string& path, std::size_t point_count, const Reconstruction& result) {
    auto bad = [&](PointId id) { return id >= point_count; };
    const bool edges_bad = std::any_of(result.edges.begin(), result.edges.end(),
                                       [&](const Edge& e) { return bad(e.a) || bad(e.b); });
    if (edges_bad || std::any_of(result.curves.ids.begin(), result.curves.ids.end(), bad) ||
        std::any_of(result.isolated.begin(), result.isolated.end(), bad))
        throw IoError(path, 0, "result refers to a point id beyond the " + std::to_string(point_count) +
                                   " input points");
}

}  // namespace

// Looks s up among the format names.
std::optional<Format> parse_format(std::string_view s) {
    const std::string name = lower(s);
    if (name.starts_with(kOgrPrefix)) return name.size() > kOgrPrefix.size() ? std::optional(Format::ogr) : std::nullopt;
    if (name == "ogr") return std::nullopt;  // needs its driver
    for (const auto& [text, format] : kNames)
        if (name == text) return format;
    return std::nullopt;
}

// The extension of the last path component, if it names a format (dot files have none).
std::optional<Format> format_from_path(std::string_view path) {
    const std::size_t slash = path.find_last_of('/');
    const std::string_view name = slash == std::string_view::npos ? path : path.substr(slash + 1);
    const std::size_t dot = name.find_last_of('.');
    if (dot == std::string_view::npos || dot == 0) return std::nullopt;
    return parse_format(name.substr(dot + 1));
}

std::string ogr_driver(Format f, std::string_view format_name) {
    switch (f) {
        case Format::gpkg: return "GPKG";
        case Format::shp: return "ESRI Shapefile";
        case Format::fgb: return "FlatGeobuf";
        case Format::ogr:
            return lower(format_name).starts_with(kOgrPrefix) ? std::string(format_name.substr(kOgrPrefix.size())) : "";
        default: return "";
    }
}

// The first name listed for f.
std::string_view format_name(Format f) {
    for (const auto& [text, format] : kNames)
        if (format == f) return text;
    return "unknown";
}

std::vector<Format> formats() {
    std::vector<Format> listed;
    for (const auto& [text, format] : kNames)
        if (format_name(format) == text) listed.push_back(format);
    return listed;
}

// The curves of a result as the curve formats show them: the refined ones
// where a μ run refined them, their vertices numbered after the input points.
struct ShownCurves {
    std::vector<Point> points;
    Reconstruction result;
};
ShownCurves with_refined_curves(std::span<const Point> points, const Reconstruction& result) {
    ShownCurves shown;
    shown.points.reserve(points.size() + result.refined.points.size());
    shown.points.assign(points.begin(), points.end());
    shown.points.insert(shown.points.end(), result.refined.points.begin(), result.refined.points.end());
    shown.result.curves = result.refined.curves;
    for (PointId& id : shown.result.curves.ids) id += static_cast<PointId>(points.size());
    shown.result.isolated = result.isolated;
    shown.result.junctions = result.junctions;  // input ids: the first points of shown.points
    shown.result.faces = result.faces;
    shown.result.duplicates = result.duplicates;
    shown.result.stats = result.stats;
    return shown;
}

namespace {

// The shapes in curve order, then the isolated points, as GIS layers.
void write_gis(const std::string& path, std::span<const Point> points, const Reconstruction& result,
               const WriteOptions& options) {
    detail::OgrOutput out(path, options.ogr_driver, options.crs, options.spool_dir);
    const std::vector<Polygon> shapes = detail::shapes_in_curve_order(result.curves);
    const detail::FeatureIds ids{result.curves.size(), result.isolated.size(), result.faces.size()};
    for (int pass = 0; pass < out.passes(); ++pass) {
        for (const Polygon& shape : shapes)
            if (out.adds(result.curves.info[shape.outer].kind == CurveKind::open, pass))
                out.add_shape(shape, points, result.curves, shape.outer);
        if (pass == 0)  // faces are polygons: with the polygons
            for (std::size_t k = 0; k < result.faces.size(); ++k) out.add_face(result.faces[k], points, ids.face_id(k));
    }
    if (!result.isolated.empty())
        out.add_points("isolated", ids.isolated_id(), result.isolated.size(), detail::batches_of(result.isolated, points));
    if (!result.junctions.empty())
        out.add_points("junction", ids.junctions_id(), result.junctions.size(),
                       detail::batches_of(result.junctions, points));
    out.commit();
}

}  // namespace

// Checks the ids, then hands over to the format's writer.
void write_result(const std::string& path, Format f, std::span<const Point> points,
                  const Reconstruction& result, const WriteOptions& options) {
    check_ids(path, points.size(), result);
    // The edge formats (.edges, .obj, .ply) name input ids, so they keep the coarse edges.
    const bool curve_format = f == Format::geojson || f == Format::geojsonl || f == Format::wkt ||
                              f == Format::csv || f == Format::svg || f == Format::png || is_gis_format(f);
    if (!result.refined.empty() && curve_format) {
        const ShownCurves shown = with_refined_curves(points, result);
        // The picture's dots and its count are the input's, not the refined vertices.
        if (f == Format::svg) return detail::write_svg_picture(path, shown.points, shown.result, points.size(), options);
        if (f == Format::png) return detail::write_png(path, shown.points, shown.result, points.size(), options);
        return write_result(path, f, shown.points, shown.result, options);
    }
    if (is_gis_format(f)) return write_gis(path, points, result, options);
    switch (f) {
        case Format::edges: return detail::write_edges_format(path, result);
        case Format::geojson: return detail::write_geojson(path, points, result, detail::geojson_head(path, options.crs));
        case Format::wkt: return detail::write_wkt(path, points, result);
        case Format::csv: return detail::write_csv(path, points, result);
        case Format::svg: return detail::write_svg_picture(path, points, result, points.size(), options);
        case Format::png: return detail::write_png(path, points, result, points.size(), options);
        case Format::geojsonl: return detail::write_geojsonl(path, points, result);
        case Format::obj: return detail::write_obj(path, points, result);
        case Format::ply: return detail::write_ply(path, points, result, options.crs);
        default: break;
    }
    throw IoError(path, 0, "unknown output format");
}

// "i j" lines through an AtomicFile.
void write_edge_list(const std::string& path, std::span<const Edge> edges) {
    AtomicFile out(path);
    detail::write_edge_lines(out, edges);
    out.commit();
}

// "x y" lines through an AtomicFile.
void write_points(const std::string& path, std::span<const Point> points) {
    AtomicFile out(path);
    for (const Point& p : points) {
        detail::write_xy(out, p, " ");
        out.write("\n");
    }
    out.commit();
}

// An NPY 1.0 header for an (n, 2) little-endian float64 array, padded to 64 bytes.
std::string npy_header(std::size_t n) {
    std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(n) + ", 2), }";
    const std::size_t unpadded = 10 + dict.size() + 1;
    dict.append((64 - unpadded % 64) % 64, ' ');
    dict.push_back('\n');
    const auto len = static_cast<std::uint16_t>(dict.size());
    std::string header = "\x93NUMPY\x01";
    header.push_back('\0');
    header.push_back(static_cast<char>(len & 0xff));
    header.push_back(static_cast<char>(len >> 8));
    return header + dict;
}

// Header, then the coordinates as raw little-endian doubles (peel::Point is two doubles).
void write_points_npy(const std::string& path, std::span<const Point> points) {
    static_assert(sizeof(Point) == 16 && std::endian::native == std::endian::little);
    AtomicFile out(path);
    out.write(npy_header(points.size()));
    const std::size_t step = std::size_t{1} << 16;
    for (std::size_t at = 0; at < points.size(); at += step) {
        const std::size_t n = std::min(step, points.size() - at);
        out.write(std::string_view(reinterpret_cast<const char*>(points.data() + at), n * sizeof(Point)));
    }
    out.commit();
}

namespace detail {

void TextBuffer::write_number(double value) {
    char text[32];
    const auto result = std::to_chars(text, text + sizeof text, value);
    text_.append(text, static_cast<std::size_t>(result.ptr - text));
}

void TextBuffer::write_number(unsigned long long value) {
    char text[24];
    const auto result = std::to_chars(text, text + sizeof text, value);
    text_.append(text, static_cast<std::size_t>(result.ptr - text));
}

void write_formatted(AtomicFile& out, std::size_t count, const std::function<std::size_t(std::size_t)>& weight,
                     const std::function<void(std::size_t, TextBuffer&)>& format) {
    constexpr std::size_t kPieceWeight = std::size_t{1} << 14, kPiecesAtOnce = 32;
    std::vector<std::pair<std::size_t, std::size_t>> pieces;
    std::vector<TextBuffer> text(kPiecesAtOnce);
    for (std::size_t k = 0; k < count;) {
        pieces.clear();
        while (k < count && pieces.size() < kPiecesAtOnce) {
            const std::size_t first = k;
            for (std::size_t w = 0; k < count && w < kPieceWeight;) w += std::max<std::size_t>(1, weight(k++));
            pieces.emplace_back(first, k);
        }
        tbb::parallel_for(std::size_t{0}, pieces.size(), [&](std::size_t i) {
            text[i].clear();
            for (std::size_t j = pieces[i].first; j < pieces[i].second; ++j) format(j, text[i]);
        });
        for (std::size_t i = 0; i < pieces.size(); ++i) out.write(text[i].text());
    }
}

void write_point_batches(AtomicFile& out, const CoordStyle& style, const PointBatches& batches) {
    out.write(style.open);
    std::size_t done = 0;
    batches([&](std::span<const Point> xy) {
        write_formatted(out, xy.size(), [](std::size_t) { return 1; }, [&](std::size_t k, TextBuffer& text) {
            if (done + k > 0) text.write(style.point_sep);
            text.write(style.point_open);
            write_xy(text, xy[k], style.coord_sep);
            text.write(style.point_close);
        });
        done += xy.size();
    });
    out.write(style.close);
}

PointBatches batches_of(std::span<const PointId> ids, std::span<const Point> points) {
    return [ids, points](const std::function<void(std::span<const Point>)>& visit) {
        constexpr std::size_t kBatch = std::size_t{1} << 16;
        std::vector<Point> xy;
        for (std::size_t at = 0; at < ids.size(); at += kBatch) {
            xy.clear();
            for (std::size_t k = at; k < std::min(ids.size(), at + kBatch); ++k) xy.push_back(points[ids[k]]);
            visit(xy);
        }
    };
}

// x, sep, y.
template <class Out>
void write_xy(Out& out, const Point& p, std::string_view sep) {
    out.write_number(p.x);
    out.write(sep);
    out.write_number(p.y);
}
template void write_xy(AtomicFile&, const Point&, std::string_view);
template void write_xy(TextBuffer&, const Point&, std::string_view);

// The list in style, index wrapping to repeat the first point of a closed ring.
template <class Out>
void write_coords(Out& out, std::span<const PointId> ids, std::span<const Point> points, const CoordStyle& style,
                  bool closed) {
    out.write(style.open);
    const std::size_t count = ids.size() + (closed && !ids.empty() ? 1 : 0);
    for (std::size_t i = 0; i < count; ++i) {
        if (i > 0) out.write(style.point_sep);
        out.write(style.point_open);
        write_xy(out, points[ids[i % ids.size()]], style.coord_sep);
        out.write(style.point_close);
    }
    out.write(style.close);
}
template void write_coords(AtomicFile&, std::span<const PointId>, std::span<const Point>, const CoordStyle&, bool);
template void write_coords(TextBuffer&, std::span<const PointId>, std::span<const Point>, const CoordStyle&, bool);

// Closed and at odd depth.
bool is_hole(const Curves& curves, std::size_t c) {
    const CurveInfo& info = curves.info[c];
    return info.kind == CurveKind::closed && info.depth % 2 != 0;
}

std::string_view csv_kind(const Curves& curves, std::size_t c) {
    if (curves.info[c].kind == CurveKind::open) return is_loop(curves, c) ? "loop" : "open";
    return curves.info[c].depth % 2 != 0 ? "hole" : "outer";
}

std::size_t shape_vertices(const Polygon& shape, const Curves& curves) {
    std::size_t vertices = curves.info[shape.outer].count;
    for (std::size_t hole : shape.holes) vertices += curves.info[hole].count;
    return vertices;
}

// Polygons plus open curves, sorted by their first curve index.
std::vector<Polygon> shapes_in_curve_order(const Curves& curves) {
    std::vector<Polygon> shapes = polygons_of(curves);
    for (std::size_t c = 0; c < curves.size(); ++c)
        if (curves.info[c].kind == CurveKind::open) shapes.push_back(Polygon{c, {}});
    std::sort(shapes.begin(), shapes.end(),
              [](const Polygon& l, const Polygon& r) { return l.outer < r.outer; });
    return shapes;
}

}  // namespace detail

}  // namespace peel::io
