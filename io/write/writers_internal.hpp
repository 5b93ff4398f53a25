// Pieces shared by the output writers, and one entry point per format.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "peel/curves.hpp"
#include "peel/io/atomic_file.hpp"
#include "peel/reconstruct.hpp"
#include "peel/types.hpp"

namespace peel::io::detail {

// How a coordinate list is spelled: the brackets around it and its points, and separators.
struct CoordStyle {
    std::string_view open;         // before the list
    std::string_view point_open;   // before each point
    std::string_view coord_sep;    // between x and y
    std::string_view point_close;  // after each point
    std::string_view point_sep;    // between points
    std::string_view close;        // after the list
};

// Text formatted in memory, with AtomicFile's calls: pieces of a file
// formatted in parallel (number formatting is most of a text writer's time).
class TextBuffer {
public:
    void write(std::string_view bytes) { text_.append(bytes); }
    void write_number(double value);
    void write_number(unsigned long long value);
    void clear() { text_.clear(); }
    const std::string& text() const { return text_; }

private:
    std::string text_;
};

// Writes items [0, count) to out in order: pieces of about kPieceWeight
// weight (weight(k) of item k, at least 1 each) are formatted into buffers on
// all threads by format(k, buffer), a few dozen pieces at a time.
void write_formatted(AtomicFile& out, std::size_t count, const std::function<std::size_t(std::size_t)>& weight,
                     const std::function<void(std::size_t, TextBuffer&)>& format);

// Hands every batch of points to the visitor, in order.
using PointBatches = std::function<void(const std::function<void(std::span<const Point>)>&)>;

// Writes the points of every batch as one list in style (formatted in parallel per batch).
void write_point_batches(AtomicFile& out, const CoordStyle& style, const PointBatches& batches);

// The points of ids, in batches.
PointBatches batches_of(std::span<const PointId> ids, std::span<const Point> points);

// Writes "x<sep>y" with both coordinates in shortest round-trip form.
template <class Out>
void write_xy(Out& out, const Point& p, std::string_view sep);

// Writes the points of ids as one list; a closed ring repeats its first point at the end.
template <class Out>
void write_coords(Out& out, std::span<const PointId> ids, std::span<const Point> points, const CoordStyle& style,
                  bool closed);

// Writes one "v x y 0" line per point (.obj).
void write_obj_vertices(AtomicFile& out, std::span<const Point> points);

// Writes one "l i j" line per edge, 1-based (.obj).
void write_obj_lines(AtomicFile& out, std::span<const Edge> edges);

// Writes one "<prefix>i j" line per edge, ids counted from base.
void write_id_pair_lines(AtomicFile& out, std::span<const Edge> edges, std::string_view prefix, PointId base);

// Writes one "i j" line per edge.
void write_edge_lines(AtomicFile& out, std::span<const Edge> edges);

// True when the edge ids of a .ply over this many vertices are uint rather than int.
bool ply_wide_ids(std::uint64_t vertices);

// The .ply header; of one length whatever the counts and the id width.
// crs: a one-line CRS text for a "comment crs" line (none when empty).
std::string ply_header(std::uint64_t vertices, std::uint64_t edges, bool wide_ids, const std::string& crs = {});

// Writes one 16-byte record (x, y) per point (.ply).
void write_ply_vertices(AtomicFile& out, std::span<const Point> points);

// Writes one 8-byte record (vertex1, vertex2) per edge (.ply).
void write_ply_edges(AtomicFile& out, std::span<const Edge> edges);

// What goes around each GeoJSON feature.
struct FeatureSeparators {
    std::string_view first_before;  // ahead of the first feature
    std::string_view before;        // ahead of every other feature
    std::string_view after;         // behind every feature
};

// The .csv header line.
constexpr std::string_view kCsvHeader = "curve,kind,order,point,x,y,parent,component,junction\n";

// The columns every .csv row of one curve repeats.
struct CsvCurve {
    std::size_t curve = 0;      // its id
    std::string_view kind;      // outer, hole, open, loop or isolated
    long long parent = -1;      // the id of the enclosing closed curve, or -1
    std::size_t component = 0;  // the id of its connected piece of the edge graph
};

// Writes one .csv row: curve,kind,order,point,x,y,parent,component,junction.
void write_csv_row(TextBuffer& out, const CsvCurve& curve, std::size_t order, PointId id, const Point& xy,
                   bool junction = false);

// What the properties of one feature say (GeoJSON, GIS layers).
struct Properties {
    std::string_view kind;  // polygon, open, loop, face, isolated or junction
    std::size_t id = 0;     // the feature id (see feature ids in docs/formats.md)
    std::size_t points = 0;
    double length = 0.0;
    double area = 0.0;                      // outer minus holes
    std::optional<std::size_t> holes;       // polygons and faces
    std::optional<std::size_t> component;   // the curve features and faces
};

// The feature ids after the curves' own: the isolated points' feature takes
// the first isolated point's .csv id, the faces and the junctions come after.
struct FeatureIds {
    std::size_t curves = 0, isolated = 0, faces = 0;
    std::size_t isolated_id() const { return curves; }
    std::size_t face_id(std::size_t k) const { return curves + isolated + k; }
    std::size_t junctions_id() const { return curves + isolated + faces; }
};

// The properties of a polygon with its holes, or of an open curve; id: its outer curve's.
Properties shape_properties(const Polygon& shape, std::span<const Point> points, const Curves& curves,
                            std::size_t id);

// The properties of a face.
Properties face_properties(const Face& face, std::span<const Point> points, std::size_t id);

// Writes one GeoJSON Polygon feature (rings closed) or LineString feature (open outer curve).
void write_geojson_shape(TextBuffer& out, const Polygon& shape, std::span<const Point> points, const Curves& curves,
                         std::size_t id);

// Writes one GeoJSON Polygon feature of kind face.
void write_geojson_face(TextBuffer& out, const Face& face, std::span<const Point> points, std::size_t id);

// Writes one WKT POLYGON (outer ring, then its holes) or LINESTRING line.
void write_wkt_shape(TextBuffer& out, const Polygon& shape, std::span<const Point> points, const Curves& curves);

// Writes one WKT POLYGON line of a face.
void write_wkt_face(TextBuffer& out, const Face& face, std::span<const Point> points);

// Writes the WKT MULTIPOINT line of the isolated points, given in batches.
void write_wkt_multipoint(AtomicFile& out, const PointBatches& batches);

// The GeoJSON text before the first feature, between features and after the last.
constexpr std::string_view kGeojsonHead = "{\"type\":\"FeatureCollection\",\"features\":[";
constexpr FeatureSeparators kGeojsonSeparators{"\n", ",\n", ""};
inline std::string_view geojson_tail(std::size_t features) { return features == 0 ? "]}\n" : "\n]}\n"; }
// GeoJSON Sequence: a feature a line.
constexpr FeatureSeparators kGeojsonlSeparators{"", "", "\n"};

// Writes a GeoJSON MultiPoint feature (the isolated points or the junctions) of
// p.points points, given in batches.
void write_geojson_multipoint(AtomicFile& out, const Properties& p, const PointBatches& batches);

// True when curve c is a closed curve at odd depth (a hole).
bool is_hole(const Curves& curves, std::size_t c);

// The .csv kind of curve c: outer, hole, open or loop.
std::string_view csv_kind(const Curves& curves, std::size_t c);

// Vertices of a shape's curves together.
std::size_t shape_vertices(const Polygon& shape, const Curves& curves);

// The output geometries in curve order: every outer boundary with its holes,
// and every open curve (as a Polygon whose outer is the curve, with no holes).
std::vector<Polygon> shapes_in_curve_order(const Curves& curves);

// Writes every feature (shapes in curve order, the faces, the isolated MultiPoint,
// the junctions' MultiPoint); returns how many.
std::size_t write_geojson_features(AtomicFile& out, std::span<const Point> points, const Reconstruction& result,
                                   const FeatureSeparators& sep);

// The format writers that write_result dispatches to; each writes path atomically.
void write_edges_format(const std::string& path, const Reconstruction& result);
void write_geojson(const std::string& path, std::span<const Point> points, const Reconstruction& result,
                   std::string_view head = kGeojsonHead);

// The GeoJSON text before the first feature, with a "crs" member naming crs
// (a CRS GDAL reads) when it is not empty. Throws IoError naming path when the
// CRS has no authority code to name it by.
std::string geojson_head(const std::string& path, const std::string& crs);
void write_wkt(const std::string& path, std::span<const Point> points, const Reconstruction& result);
void write_csv(const std::string& path, std::span<const Point> points, const Reconstruction& result);
// The first input_points of points are the input, drawn as dots (all of them
// unless told); the others are vertices of refined curves, drawn only in those.
void write_svg(const std::string& path, std::span<const Point> points, const Reconstruction& result,
               std::size_t input_points = static_cast<std::size_t>(-1));
void write_geojsonl(const std::string& path, std::span<const Point> points, const Reconstruction& result);
void write_obj(const std::string& path, std::span<const Point> points, const Reconstruction& result);
void write_ply(const std::string& path, std::span<const Point> points, const Reconstruction& result,
               const std::string& crs = {});

}  // namespace peel::io::detail
