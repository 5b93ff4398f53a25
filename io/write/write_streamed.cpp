// The .csv and .geojsonl formats from a streaming run's curves, a curve (or
// a polygon with its holes) at a time: the bytes of the in-memory writers.
#include <numeric>
#include <stdexcept>

#include "peel/io/writers.hpp"
#include "write/writers_internal.hpp"

namespace peel::io {
namespace {

// The kind column of a curve.
std::string_view kind_of(const StreamedCurves::Curve& c) {
    if (c.kind == CurveKind::open) return "open";
    return c.depth % 2 != 0 ? "hole" : "outer";
}

// Rows of every curve vertex, then of every isolated point.
void write_csv_streamed(AtomicFile& out, const StreamedCurves& curves) {
    out.write(detail::kCsvHeader);
    curves.for_each_curve([&](std::size_t index, const StreamedCurves::Curve& c) {
        for (std::size_t i = 0; i < c.ids.size(); ++i) detail::write_csv_row(out, index, kind_of(c), i, c.ids[i], c.xy[i]);
    });
    std::size_t index = curves.size();
    curves.for_each_isolated([&](std::span<const PointId> ids, std::span<const Point> xy) {
        for (std::size_t i = 0; i < ids.size(); ++i) detail::write_csv_row(out, index++, "isolated", 0, ids[i], xy[i]);
    });
}

// One feature a line: each shape as one small Curves over its own points, then the isolated MultiPoint.
void write_geojsonl_streamed(AtomicFile& out, const StreamedCurves& curves) {
    Curves shape_curves;
    std::vector<Point> shape_points;
    const auto add = [&](const StreamedCurves::Curve& c) {
        shape_curves.info.push_back(CurveInfo{c.kind, shape_points.size(), c.ids.size(), c.depth, -1});
        shape_points.insert(shape_points.end(), c.xy.begin(), c.xy.end());
    };
    curves.for_each_shape([&](const StreamedCurves::Curve& outer, std::span<const StreamedCurves::Curve> holes) {
        shape_curves.info.clear(), shape_points.clear();
        add(outer);
        Polygon shape{0, {}};
        for (const StreamedCurves::Curve& hole : holes) shape.holes.push_back(shape_curves.info.size()), add(hole);
        shape_curves.ids.resize(shape_points.size());
        std::iota(shape_curves.ids.begin(), shape_curves.ids.end(), PointId{0});
        detail::write_geojson_shape(out, shape, shape_points, shape_curves);
        out.write("\n");
    });
    if (curves.isolated() == 0) return;
    detail::write_geojson_multipoint(out, curves.isolated(), [&](const std::function<void(std::span<const Point>)>& visit) {
        curves.for_each_isolated([&](std::span<const PointId>, std::span<const Point> xy) { visit(xy); });
    });
    out.write("\n");
}

}  // namespace

void write_streamed_curves(const std::string& path, Format f, const StreamedCurves& curves) {
    AtomicFile out(path);
    if (f == Format::csv) write_csv_streamed(out, curves);
    else if (f == Format::geojsonl) write_geojsonl_streamed(out, curves);
    else throw std::invalid_argument("write_streamed_curves: not a curve format a streaming run writes");
    out.commit();
}

}  // namespace peel::io
