// The output of `peel simplify`: the retained points as "x y id role" lines.
#include "write/writers_internal.hpp"

namespace peel::io {
namespace {

// Writes one "x y id role" line.
void write_retained(AtomicFile& out, std::span<const Point> points, PointId id, std::string_view role) {
    detail::write_xy(out, points[id], " ");
    out.write(" ");
    out.write_number(static_cast<unsigned long long>(id));
    out.write(role);
}

}  // namespace

void write_simplified(const std::string& path, std::span<const Point> points, const Simplification& simplified) {
    AtomicFile out(path);
    out.write("x y id role\n");
    const std::vector<PointId>& centres = simplified.centres;
    const std::vector<PointId>& removed = simplified.removed;
    const std::vector<PointId>& duplicates = simplified.duplicates;
    std::size_t c = 0, r = 0, d = 0;
    for (PointId p = 0; p < points.size(); ++p) {
        if (d < duplicates.size() && duplicates[d] == p) {
            ++d;
        } else if (r < removed.size() && removed[r] == p) {
            ++r;
        } else if (c < centres.size() && centres[c] == p) {
            ++c;
            write_retained(out, points, p, " centre\n");
        } else {
            write_retained(out, points, p, " kept\n");
        }
    }
    out.commit();
}

}  // namespace peel::io
