// The .csv format: one row per curve vertex, then one per isolated point.
#include <algorithm>

#include "write/writers_internal.hpp"

namespace peel::io::detail {

// Writes one row: curve,kind,order,point,x,y,parent,component,junction.
void write_csv_row(TextBuffer& out, const CsvCurve& curve, std::size_t order, PointId id, const Point& xy,
                   bool junction) {
    out.write_number(static_cast<unsigned long long>(curve.curve));
    out.write(",");
    out.write(curve.kind);
    out.write(",");
    out.write_number(static_cast<unsigned long long>(order));
    out.write(",");
    out.write_number(static_cast<unsigned long long>(id));
    out.write(",");
    write_xy(out, xy, ",");
    out.write(",");
    if (curve.parent < 0) out.write("-1");
    else out.write_number(static_cast<unsigned long long>(curve.parent));
    out.write(",");
    out.write_number(static_cast<unsigned long long>(curve.component));
    out.write(junction ? ",1\n" : ",0\n");
}

// Header, curve vertices in curve order, then the isolated points as one-point curves.
void write_csv(const std::string& path, std::span<const Point> points, const Reconstruction& result) {
    AtomicFile out(path);
    out.write(kCsvHeader);
    const Curves& curves = result.curves;
    const auto junction = [&](PointId id) {
        return std::binary_search(result.junctions.begin(), result.junctions.end(), id);
    };
    write_formatted(out, curves.size(), [&](std::size_t c) { return curves.info[c].count; },
                    [&](std::size_t c, TextBuffer& text) {
                        const CurveInfo& info = curves.info[c];
                        const CsvCurve row{c, csv_kind(curves, c), info.parent, info.component};
                        const auto ids = curves.vertices(c);
                        for (std::size_t i = 0; i < ids.size(); ++i)
                            write_csv_row(text, row, i, ids[i], points[ids[i]], junction(ids[i]));
                    });
    write_formatted(out, result.isolated.size(), [](std::size_t) { return 1; }, [&](std::size_t k, TextBuffer& text) {
        const std::size_t id = curves.size() + k;
        write_csv_row(text, CsvCurve{id, "isolated", -1, id}, 0, result.isolated[k], points[result.isolated[k]]);
    });
    out.commit();
}

}  // namespace peel::io::detail
