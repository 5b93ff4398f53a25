// The segment grid behind the distance and crossing metrics.
#include "segment_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peel::evaluate::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Twice the signed area of (p, q, r): > 0 when counter-clockwise.
double orient(const Point& p, const Point& q, const Point& r) {
    return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
}

// Sign of a value: -1, 0 or 1.
int sign(double v) { return (v > 0.0) - (v < 0.0); }

}  // namespace

double point_segment_distance(const Point& x, const Segment& s) {
    const double dx = s.q.x - s.p.x, dy = s.q.y - s.p.y;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? ((x.x - s.p.x) * dx + (x.y - s.p.y) * dy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return std::hypot(x.x - (s.p.x + t * dx), x.y - (s.p.y + t * dy));
}

bool properly_cross(const Segment& s, const Segment& t) {
    if (s.a == t.a || s.a == t.b || s.b == t.a || s.b == t.b) return false;
    const int o1 = sign(orient(s.p, s.q, t.p)), o2 = sign(orient(s.p, s.q, t.q));
    const int o3 = sign(orient(t.p, t.q, s.p)), o4 = sign(orient(t.p, t.q, s.q));
    return o1 * o2 < 0 && o3 * o4 < 0;
}

SegmentGrid::SegmentGrid(std::vector<Segment> segments, double cell_hint) : segments_(std::move(segments)) {
    if (segments_.empty()) return;
    double x1 = -kInf, y1 = -kInf;
    x0_ = y0_ = kInf;
    for (const Segment& s : segments_) {
        x0_ = std::min({x0_, s.p.x, s.q.x});
        y0_ = std::min({y0_, s.p.y, s.q.y});
        x1 = std::max({x1, s.p.x, s.q.x});
        y1 = std::max({y1, s.p.y, s.q.y});
    }
    const double w = x1 - x0_, h = y1 - y0_;
    const double n = static_cast<double>(segments_.size());
    cell_ = std::max({cell_hint, std::sqrt(w * h / (4.0 * n)), std::max(w, h) / (4.0 * n), 1e-300});
    nx_ = static_cast<std::size_t>(w / cell_) + 1;
    ny_ = static_cast<std::size_t>(h / cell_) + 1;

    std::vector<std::pair<std::size_t, std::uint32_t>> pairs;
    for (std::uint32_t i = 0; i < segments_.size(); ++i) add_cells(i, pairs);
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    start_.assign(nx_ * ny_ + 1, 0);
    for (const auto& [c, i] : pairs) ++start_[c + 1];
    for (std::size_t c = 0; c < nx_ * ny_; ++c) start_[c + 1] += start_[c];
    items_.reserve(pairs.size());
    for (const auto& [c, i] : pairs) items_.push_back(i);
}

// The cell index along one axis of coordinate v, clamped to the grid.
std::size_t SegmentGrid::cell_of(double v, double origin, std::size_t count) const {
    const double k = std::floor((v - origin) / cell_);
    if (!(k > 0.0)) return 0;
    return std::min(static_cast<std::size_t>(k), count - 1);
}

// Adds (cell, index) for every cell segment `index` passes through: the
// segment is cut into pieces no longer than a cell, each covering <= 2 x 2 cells.
void SegmentGrid::add_cells(std::uint32_t index, std::vector<std::pair<std::size_t, std::uint32_t>>& out) const {
    const Segment& s = segments_[index];
    const double len = std::hypot(s.q.x - s.p.x, s.q.y - s.p.y);
    const auto pieces = static_cast<std::size_t>(std::ceil(len / cell_)) + 1;
    for (std::size_t k = 0; k < pieces; ++k) {
        const double t0 = static_cast<double>(k) / static_cast<double>(pieces);
        const double t1 = static_cast<double>(k + 1) / static_cast<double>(pieces);
        const double ax = s.p.x + t0 * (s.q.x - s.p.x), bx = s.p.x + t1 * (s.q.x - s.p.x);
        const double ay = s.p.y + t0 * (s.q.y - s.p.y), by = s.p.y + t1 * (s.q.y - s.p.y);
        const std::size_t i0 = cell_of(std::min(ax, bx), x0_, nx_), i1 = cell_of(std::max(ax, bx), x0_, nx_);
        const std::size_t j0 = cell_of(std::min(ay, by), y0_, ny_), j1 = cell_of(std::max(ay, by), y0_, ny_);
        for (std::size_t j = j0; j <= j1; ++j)
            for (std::size_t i = i0; i <= i1; ++i) out.emplace_back(j * nx_ + i, index);
    }
}

// The smaller of best and the distance from x to the segments of one cell.
double SegmentGrid::cell_distance(const Point& x, std::size_t cell, double best) const {
    for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k)
        best = std::min(best, point_segment_distance(x, segments_[items_[k]]));
    return best;
}

// The smaller of best and the distance to the segments of the cells at Chebyshev ring r.
double SegmentGrid::ring_distance(const Point& x, std::size_t ci, std::size_t cj, std::size_t r, double best) const {
    const auto lo = [r](std::size_t c) { return c >= r ? c - r : 0; };
    const std::size_t i0 = lo(ci), i1 = std::min(ci + r, nx_ - 1);
    const std::size_t j0 = lo(cj), j1 = std::min(cj + r, ny_ - 1);
    for (std::size_t j = j0; j <= j1; ++j) {
        const bool edge_row = j + r == cj || j == cj + r;
        for (std::size_t i = i0; i <= i1; ++i)
            if (edge_row || i + r == ci || i == ci + r) best = cell_distance(x, j * nx_ + i, best);
    }
    return best;
}

double SegmentGrid::nearest_distance(const Point& x) const {
    if (segments_.empty()) return kInf;
    const std::size_t ci = cell_of(x.x, x0_, nx_), cj = cell_of(x.y, y0_, ny_);
    double best = kInf;
    // Cells beyond ring r are at least r cells away from x.
    for (std::size_t r = 0; r < std::max(nx_, ny_); ++r) {
        best = ring_distance(x, ci, cj, r, best);
        if (best <= static_cast<double>(r) * cell_) break;
    }
    return best;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> SegmentGrid::candidate_pairs() const {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (std::size_t c = 0; c + 1 < start_.size(); ++c)
        for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k)
            for (std::uint32_t l = k + 1; l < start_[c + 1]; ++l)
                pairs.emplace_back(std::min(items_[k], items_[l]), std::max(items_[k], items_[l]));
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    return pairs;
}

}  // namespace peel::evaluate::detail
