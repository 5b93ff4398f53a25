// The lattice kind's points (see lattice.hpp).
#include "lattice.hpp"

#include <cmath>

namespace peel::generate::detail {

// Rounds samples to the lattice, dropping those that land on an occupied point.
std::size_t snap_samples(Vec* pts, std::size_t count, double sigma, IntPointSet& taken) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < count; ++i) {
        const Vec q{std::round(pts[i].x * sigma), std::round(pts[i].y * sigma)};
        if (taken.insert(static_cast<std::int64_t>(q.x), static_cast<std::int64_t>(q.y))) pts[kept++] = q;
    }
    return kept;
}

// Writes the lattice block (all integer points of a k x k square).
void write_block(const Block& bl, Sink& sink, IntPointSet& taken) {
    for (std::int64_t v = 0; v < bl.k; ++v) {
        for (std::int64_t u = 0; u < bl.k; ++u) {
            taken.insert(bl.x0 + u, bl.y0 + v);
            sink.put({static_cast<double>(bl.x0 + u), static_cast<double>(bl.y0 + v)});
        }
    }
}

}  // namespace peel::generate::detail
