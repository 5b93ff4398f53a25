// The .csv, .geojson(l) and .wkt formats from a streaming run's curves: the curves
// come one at a time and are gathered into batches, which are formatted in
// parallel pieces like the in-memory writers' (and to their bytes).
#include <numeric>

#include "gis/ogr_output.hpp"
#include "peel/errors.hpp"
#include "peel/io/writers.hpp"
#include "write/writers_internal.hpp"

namespace peel::io {
namespace {

constexpr std::size_t kBatchVertices = std::size_t{1} << 20;  // vertices gathered before they are formatted

// Shapes (or curves: shapes without holes) gathered for formatting: each one
// a small Curves over its own points, its outer boundary first.
class ShapeBatch {
public:
    // Adds a shape, the number-th written.
    void add(std::size_t number, const StreamedCurves::Curve& outer, std::span<const StreamedCurves::Curve> holes) {
        vertices_ += shapes_.emplace_back(shape_of(number, outer, holes)).points.size();
    }
    bool full() const { return vertices_ >= kBatchVertices; }
    // Writes the shapes through format(shape, text) and empties the batch.
    template <class Format>
    void write(AtomicFile& out, Format format) {
        detail::write_formatted(out, shapes_.size(), [&](std::size_t k) { return shapes_[k].points.size(); },
                                [&](std::size_t k, detail::TextBuffer& text) { format(shapes_[k], text); });
        shapes_.clear();
        vertices_ = 0;
    }

    struct Shape {
        std::size_t number = 0;  // its place among the shapes written
        std::size_t id = 0;      // its outer curve's id
        Curves curves;
        std::vector<Point> points;
        std::vector<PointId> ids;  // input ids, by local index
        Polygon polygon{0, {}};
    };

    // One shape on its own points, the number-th written.
    static Shape shape_of(std::size_t number, const StreamedCurves::Curve& outer,
                          std::span<const StreamedCurves::Curve> holes) {
        Shape s;
        s.number = number;
        s.id = outer.index;
        add_curve(s, outer);
        for (const StreamedCurves::Curve& hole : holes) {
            s.polygon.holes.push_back(s.curves.size());
            add_curve(s, hole);
        }
        return s;
    }

private:
    static void add_curve(Shape& s, const StreamedCurves::Curve& c) {
        const std::size_t first = s.points.size();
        s.curves.info.push_back(CurveInfo{c.kind, first, c.ids.size(), c.depth, c.parent, c.index});
        s.points.insert(s.points.end(), c.xy.begin(), c.xy.end());
        s.ids.insert(s.ids.end(), c.ids.begin(), c.ids.end());
        s.curves.ids.resize(s.points.size());
        std::iota(s.curves.ids.begin() + static_cast<std::ptrdiff_t>(first), s.curves.ids.end(), PointId(first));
    }

    std::vector<Shape> shapes_;
    std::size_t vertices_ = 0;
};

// Rows of one curve (a shape of one curve in the batch).
void format_csv_curve(const ShapeBatch::Shape& s, detail::TextBuffer& text) {
    const CurveInfo& info = s.curves.info[0];
    const detail::CsvCurve row{s.id, detail::csv_kind(s.curves, 0), info.parent, info.component};
    for (std::size_t i = 0; i < s.ids.size(); ++i) detail::write_csv_row(text, row, i, s.ids[i], s.points[i]);
}

// Rows of every curve vertex, then of every isolated point.
void write_csv_streamed(AtomicFile& out, const StreamedCurves& curves) {
    out.write(detail::kCsvHeader);
    ShapeBatch batch;
    curves.for_each_curve([&](std::size_t number, const StreamedCurves::Curve& c) {
        batch.add(number, c, {});
        if (batch.full()) batch.write(out, format_csv_curve);
    });
    batch.write(out, format_csv_curve);
    std::size_t index = curves.size();
    curves.for_each_isolated([&](std::span<const PointId> ids, std::span<const Point> xy) {
        detail::write_formatted(out, ids.size(), [](std::size_t) { return 1; }, [&](std::size_t i, detail::TextBuffer& text) {
            detail::write_csv_row(text, detail::CsvCurve{index + i, "isolated", -1, index + i}, 0, ids[i], xy[i]);
        });
        index += ids.size();
    });
}

// Every shape through format(shape, text, number) in order; returns how many.
template <class Format>
std::size_t write_shapes(AtomicFile& out, const StreamedCurves& curves, Format format) {
    std::size_t shapes = 0;
    ShapeBatch batch;
    const auto write = [&](const ShapeBatch::Shape& s, detail::TextBuffer& text) { format(s, text); };
    curves.for_each_shape([&](const StreamedCurves::Curve& outer, std::span<const StreamedCurves::Curve> holes) {
        batch.add(shapes++, outer, holes);
        if (batch.full()) batch.write(out, write);
    });
    batch.write(out, write);
    return shapes;
}

// The isolated points, in batches.
detail::PointBatches isolated_batches(const StreamedCurves& curves) {
    return [&curves](const std::function<void(std::span<const Point>)>& visit) {
        curves.for_each_isolated([&](std::span<const PointId>, std::span<const Point> xy) { visit(xy); });
    };
}

// The GeoJSON features between their separators, then the isolated MultiPoint; returns how many.
std::size_t write_features_streamed(AtomicFile& out, const StreamedCurves& curves, const detail::FeatureSeparators& sep) {
    std::size_t written = write_shapes(out, curves, [&](const ShapeBatch::Shape& s, detail::TextBuffer& text) {
        text.write(s.number == 0 ? sep.first_before : sep.before);
        detail::write_geojson_shape(text, s.polygon, s.points, s.curves, s.id);
        text.write(sep.after);
    });
    if (curves.isolated() == 0) return written;
    out.write(written++ == 0 ? sep.first_before : sep.before);
    const detail::Properties p{"isolated", curves.size(), curves.isolated(), 0.0, 0.0, std::nullopt, std::nullopt};
    detail::write_geojson_multipoint(out, p, isolated_batches(curves));
    out.write(sep.after);
    return written;
}

// Shapes a line, then the MULTIPOINT line.
void write_wkt_streamed(AtomicFile& out, const StreamedCurves& curves) {
    write_shapes(out, curves, [](const ShapeBatch::Shape& s, detail::TextBuffer& text) {
        detail::write_wkt_shape(text, s.polygon, s.points, s.curves);
    });
    if (curves.isolated() > 0) detail::write_wkt_multipoint(out, isolated_batches(curves));
}

// The shapes, one at a time, then the isolated points, as GIS layers.
void write_gis_streamed(const std::string& path, const StreamedCurves& curves, const WriteOptions& options) {
    detail::OgrOutput out(path, options.ogr_driver, options.crs, options.spool_dir);
    for (int pass = 0; pass < out.passes(); ++pass)
        curves.for_each_shape([&](const StreamedCurves::Curve& outer, std::span<const StreamedCurves::Curve> holes) {
            if (!out.adds(outer.kind == CurveKind::open, pass)) return;
            const ShapeBatch::Shape s = ShapeBatch::shape_of(0, outer, holes);
            out.add_shape(s.polygon, s.points, s.curves, s.id);
        });
    if (curves.isolated() > 0) out.add_points("isolated", curves.size(), curves.isolated(), isolated_batches(curves));
    out.commit();
}

}  // namespace

void write_streamed_curves(const std::string& path, Format f, const StreamedCurves& curves,
                           const WriteOptions& options) {
    if (is_gis_format(f)) return write_gis_streamed(path, curves, options);
    const std::string head = f == Format::geojson ? detail::geojson_head(path, options.crs) : std::string();
    AtomicFile out(path);
    switch (f) {
        case Format::csv: write_csv_streamed(out, curves); break;
        case Format::geojsonl: write_features_streamed(out, curves, detail::kGeojsonlSeparators); break;
        case Format::geojson:
            out.write(head);
            out.write(detail::geojson_tail(write_features_streamed(out, curves, detail::kGeojsonSeparators)));
            break;
        case Format::wkt: write_wkt_streamed(out, curves); break;
        default:
            throw InvalidOption("format", std::string(format_name(f)), "not a curve format a streaming run writes",
                                "write_streamed_curves: not a curve format a streaming run writes");
    }
    out.commit();
}

}  // namespace peel::io
