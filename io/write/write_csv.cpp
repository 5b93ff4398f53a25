// The .csv format: one row per curve vertex, then one per isolated point.
#include "write/writers_internal.hpp"

namespace peel::io::detail {

// Writes one row: curve,kind,order,point,x,y.
void write_csv_row(TextBuffer& out, std::size_t curve, std::string_view kind, std::size_t order, PointId id,
                   const Point& xy) {
    out.write_number(static_cast<unsigned long long>(curve));
    out.write(",");
    out.write(kind);
    out.write(",");
    out.write_number(static_cast<unsigned long long>(order));
    out.write(",");
    out.write_number(static_cast<unsigned long long>(id));
    out.write(",");
    write_xy(out, xy, ",");
    out.write("\n");
}

// Header, curve vertices in curve order, then the isolated points as one-point curves.
void write_csv(const std::string& path, std::span<const Point> points, const Reconstruction& result) {
    AtomicFile out(path);
    out.write(kCsvHeader);
    const Curves& curves = result.curves;
    write_formatted(out, curves.size(), [&](std::size_t c) { return curves.info[c].count; },
                    [&](std::size_t c, TextBuffer& text) {
                        const auto ids = curves.vertices(c);
                        for (std::size_t i = 0; i < ids.size(); ++i)
                            write_csv_row(text, c, csv_kind(curves.info[c].kind, curves.info[c].depth), i, ids[i], points[ids[i]]);
                    });
    write_formatted(out, result.isolated.size(), [](std::size_t) { return 1; }, [&](std::size_t k, TextBuffer& text) {
        write_csv_row(text, curves.size() + k, "isolated", 0, result.isolated[k], points[result.isolated[k]]);
    });
    out.commit();
}

}  // namespace peel::io::detail
