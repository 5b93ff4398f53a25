// The segment indexes behind the distance and crossing metrics.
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

double point_segment_distance2(const Point& x, const Segment& s) {
    const double dx = s.q.x - s.p.x, dy = s.q.y - s.p.y;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? ((x.x - s.p.x) * dx + (x.y - s.p.y) * dy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double ex = x.x - (s.p.x + t * dx), ey = x.y - (s.p.y + t * dy);
    return ex * ex + ey * ey;
}

double point_segment_distance(const Point& x, const Segment& s) { return std::sqrt(point_segment_distance2(x, s)); }

bool properly_cross(const Segment& s, const Segment& t) {
    if (s.a == t.a || s.a == t.b || s.b == t.a || s.b == t.b) return false;
    const int o1 = sign(orient(s.p, s.q, t.p)), o2 = sign(orient(s.p, s.q, t.q));
    const int o3 = sign(orient(t.p, t.q, s.p)), o4 = sign(orient(t.p, t.q, s.q));
    return o1 * o2 < 0 && o3 * o4 < 0;
}

SegmentTree::SegmentTree(std::vector<Segment> segments) : segments_(std::move(segments)) {
    order_.resize(segments_.size());
    for (std::uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
    if (!segments_.empty()) build(0, static_cast<std::uint32_t>(order_.size()));
}

// Builds the node for order_[begin, end) and its subtree; returns its index.
std::uint32_t SegmentTree::build(std::uint32_t begin, std::uint32_t end) {
    constexpr std::uint32_t kLeafSize = 8;
    Node node{kInf, kInf, -kInf, -kInf, begin, end};
    for (std::uint32_t k = begin; k < end; ++k) {
        const Segment& s = segments_[order_[k]];
        node.x0 = std::min({node.x0, s.p.x, s.q.x});
        node.x1 = std::max({node.x1, s.p.x, s.q.x});
        node.y0 = std::min({node.y0, s.p.y, s.q.y});
        node.y1 = std::max({node.y1, s.p.y, s.q.y});
    }
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(node);
    if (end - begin <= kLeafSize) return index;
    // Split at the median midpoint along the box's longer side.
    const bool by_x = node.x1 - node.x0 >= node.y1 - node.y0;
    const auto mid_of = [&](std::uint32_t i) {
        const Segment& s = segments_[i];
        return by_x ? s.p.x + s.q.x : s.p.y + s.q.y;
    };
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](std::uint32_t l, std::uint32_t r) { return mid_of(l) < mid_of(r); });
    const std::uint32_t left = build(begin, mid);
    const std::uint32_t right = build(mid, end);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
}

// Squared distance from x to a node's box (0 inside): a lower bound for its segments.
double SegmentTree::box_distance2(const Node& n, const Point& x) {
    const double dx = std::max({n.x0 - x.x, 0.0, x.x - n.x1});
    const double dy = std::max({n.y0 - x.y, 0.0, x.y - n.y1});
    return dx * dx + dy * dy;
}

std::pair<double, std::uint32_t> SegmentTree::nearest(const Point& x, std::uint32_t hint) const {
    double best = kInf;  // squared
    std::uint32_t arg = kNoHint;
    if (nodes_.empty()) return {best, arg};
    if (hint < segments_.size()) {
        best = point_segment_distance2(x, segments_[hint]);
        arg = hint;
    }
    std::uint32_t stack[64];  // depth <= log2(segments) + 1
    std::size_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& n = nodes_[stack[--top]];
        if (box_distance2(n, x) >= best) continue;
        if (n.left == 0) {
            for (std::uint32_t k = n.begin; k < n.end; ++k) {
                const double d = point_segment_distance2(x, segments_[order_[k]]);
                if (d < best) {
                    best = d;
                    arg = order_[k];
                }
            }
            continue;
        }
        // Push the farther child first so the nearer one is searched first.
        const bool left_first = box_distance2(nodes_[n.left], x) <= box_distance2(nodes_[n.right], x);
        stack[top++] = left_first ? n.right : n.left;
        stack[top++] = left_first ? n.left : n.right;
    }
    return {std::sqrt(best), arg};  // squared distances inside: sqrt is monotone and exact per value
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
