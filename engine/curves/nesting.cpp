// Nesting of closed curves by vertical ray shooting over column buckets.
//
// Think of a sweep in (x, y) order. At the lex-smallest vertex v of each
// closed curve C, the curve edge directly below v decides: if that edge has
// its curve's interior above it, v (and so all of C) lies inside that curve;
// otherwise C shares that curve's parent. The owner of that edge starts
// earlier in (x, y) order, so parents are assigned in that order.
//
// The edge below v is found without a sweep: edges are bucketed by the
// vertical columns they span, and each query scans v's column for the edges
// active at v in the sweep (lo < v < hi in (x, y) order) and below it,
// keeping the topmost. Queries are independent and run in parallel. All
// tests use the exact orientation predicate.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include <tbb/parallel_for.h>

#include "engine/curves/assemble.hpp"
#include "engine/geometry/orientation.hpp"

namespace peel {
namespace {

constexpr std::uint32_t kNoEdge = ~std::uint32_t{0};

// One closed-curve edge, by its lex-smaller (lo) and lex-larger (hi) end.
struct CurveEdge {
    PointId lo, hi;
    std::uint32_t curve;
    bool interior_above;
};

// True when edge a lies below edge b where both are active (their (x, y)
// ranges overlap and they do not cross).
bool below(const CurveEdge& a, const CurveEdge& b, std::span<const Point> points) {
    const Point &alo = points[a.lo], &blo = points[b.lo];
    if (a.lo == b.lo) return orientation(alo, points[a.hi], points[b.hi]) > 0;
    if (lex_less(blo, alo)) return orientation(blo, points[b.hi], alo) < 0;
    return orientation(alo, points[a.hi], blo) > 0;
}

// True when closed curve c runs counter-clockwise (exact: decided at its lex-smallest vertex).
bool is_ccw(const Curves& curves, std::size_t c, std::span<const Point> points) {
    const auto ids = curves.vertices(c);
    return orientation(points[ids.back()], points[ids[0]], points[ids[1]]) > 0;
}

// Reverses closed curve c in place, keeping its first vertex first.
void reverse_closed(Curves& curves, std::size_t c) {
    auto first = curves.ids.begin() + static_cast<std::ptrdiff_t>(curves.info[c].first);
    std::reverse(first + 1, first + static_cast<std::ptrdiff_t>(curves.info[c].count));
}

// All closed-curve edges with the side their curve's interior is on, curve by
// curve (filled in parallel at each curve's offset).
std::vector<CurveEdge> closed_curve_edges(const Curves& curves, std::span<const Point> points) {
    std::vector<std::size_t> first(curves.size() + 1, 0);
    for (std::size_t c = 0; c < curves.size(); ++c)
        first[c + 1] = first[c] + (curves.info[c].kind == CurveKind::closed ? curves.info[c].count : 0);
    std::vector<CurveEdge> edges(first.back());
    tbb::parallel_for(std::size_t{0}, curves.size(), [&](std::size_t c) {
        const CurveInfo& info = curves.info[c];
        if (info.kind != CurveKind::closed) return;
        const bool ccw = is_ccw(curves, c, points);
        for (std::size_t i = 0; i < info.count; ++i) {
            const PointId from = curves.ids[info.first + i];
            const PointId to = curves.ids[info.first + (i + 1) % info.count];
            const bool rightward = lex_less(points[from], points[to]);
            edges[first[c] + i] = CurveEdge{rightward ? from : to, rightward ? to : from, static_cast<std::uint32_t>(c),
                                            rightward == ccw};
        }
    });
    return edges;
}

// Edges bucketed by the vertical columns of a uniform division of the x range.
class Columns {
public:
    // queries: how many points will be looked up. Two columns a lookup: each
    // lookup scans one column, and narrower columns only add entries for the
    // edges that span several (the fill, not the lookups, took the time).
    Columns(const std::vector<CurveEdge>& edges, std::span<const Point> points, std::size_t queries) : points_(points) {
        double lo = INFINITY, hi = -INFINITY;
        for (const CurveEdge& e : edges) lo = std::min(lo, points[e.lo].x), hi = std::max(hi, points[e.hi].x);
        min_x_ = lo;
        count_ = static_cast<std::uint32_t>(std::clamp<std::size_t>(std::min(2 * queries, edges.size() / 64), 1, 1 << 20));
        width_ = (hi - lo) / count_;
        if (!(width_ > 0) || !std::isfinite(width_)) count_ = 1, width_ = 1;
        per_width_ = 1.0 / width_;
        fill(edges);
    }

    // The edges of the column holding x.
    std::span<const std::uint32_t> at(double x) const {
        const std::uint32_t c = column(x);
        return {edge_.data() + start_[c], start_[c + 1] - start_[c]};
    }

private:
    // Column of x, clamped; monotone in x, so a span [lo, hi] covers columns column(lo)..column(hi).
    std::uint32_t column(double x) const {
        const double t = (x - min_x_) * per_width_;
        if (!(t > 0)) return 0;
        return t >= count_ ? count_ - 1 : static_cast<std::uint32_t>(t);
    }

    // Counting sort of edge indices into every column their x range touches,
    // in parallel over blocks of edges, each column's list in ascending order.
    void fill(const std::vector<CurveEdge>& edges) {
        const std::size_t blocks = std::clamp<std::size_t>(edges.size() / 65536, 1, 8);
        const auto block_edges = [&](std::size_t b) {
            return std::pair{edges.size() * b / blocks, edges.size() * (b + 1) / blocks};
        };
        const auto for_each_column = [&](const CurveEdge& e, auto&& visit) {
            for (std::uint32_t c = column(points_[e.lo].x), last = column(points_[e.hi].x); c <= last; ++c) visit(c);
        };
        std::vector<std::size_t> slot(blocks * count_, 0);  // slot[b * count_ + c]: block b's count in column c, then its next slot
        tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
            const auto [begin, end] = block_edges(b);
            for (std::size_t i = begin; i < end; ++i)
                for_each_column(edges[i], [&](std::uint32_t c) { ++slot[b * count_ + c]; });
        });
        start_.assign(count_ + 1, 0);
        std::size_t total = 0;
        for (std::uint32_t c = 0; c < count_; ++c) {
            start_[c] = total;
            for (std::size_t b = 0; b < blocks; ++b) total += std::exchange(slot[b * count_ + c], total);
        }
        start_[count_] = total;
        edge_.resize(total);
        tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
            const auto [begin, end] = block_edges(b);
            for (std::size_t i = begin; i < end; ++i)
                for_each_column(edges[i],
                                [&](std::uint32_t c) { edge_[slot[b * count_ + c]++] = static_cast<std::uint32_t>(i); });
        });
    }

    std::span<const Point> points_;
    double min_x_ = 0, width_ = 1, per_width_ = 1;
    std::uint32_t count_ = 1;
    std::vector<std::size_t> start_;
    std::vector<std::uint32_t> edge_;
};

// The edge directly below v among those active at v in the (x, y) sweep, or kNoEdge.
std::uint32_t edge_below(const Point& v, const Columns& columns, const std::vector<CurveEdge>& edges,
                         std::span<const Point> points) {
    std::uint32_t best = kNoEdge;
    for (std::uint32_t i : columns.at(v.x)) {
        const CurveEdge& e = edges[i];
        const Point &lo = points[e.lo], &hi = points[e.hi];
        if (!lex_less(lo, v) || !lex_less(v, hi) || orientation(lo, hi, v) <= 0) continue;
        if (best == kNoEdge || below(edges[best], e, points)) best = i;
    }
    return best;
}

}  // namespace

void nest_closed_curves(Curves& curves, std::span<const Point> points) {
    const std::vector<CurveEdge> edges = closed_curve_edges(curves, points);
    if (edges.empty()) return;
    std::vector<std::uint32_t> closed, below_first(curves.size(), kNoEdge);
    for (std::uint32_t c = 0; c < curves.size(); ++c)
        if (curves.info[c].kind == CurveKind::closed) closed.push_back(c);
    const Columns columns(edges, points, closed.size());
    tbb::parallel_for(std::size_t{0}, closed.size(), [&](std::size_t k) {
        below_first[closed[k]] = edge_below(points[curves.vertices(closed[k])[0]], columns, edges, points);
    });
    // Curves are in canonical order, closed ones first by their first vertex: parents come first.
    for (std::uint32_t c : closed) {
        CurveInfo& info = curves.info[c];
        const std::uint32_t e = below_first[c];
        info.parent = e == kNoEdge ? -1 : edges[e].interior_above ? int(edges[e].curve) : curves.info[edges[e].curve].parent;
        info.depth = info.parent < 0 ? 0 : curves.info[static_cast<std::size_t>(info.parent)].depth + 1;
    }
    for (std::uint32_t c : closed)
        if (is_ccw(curves, c, points) != (curves.info[c].depth % 2 == 0)) reverse_closed(curves, c);
}

}  // namespace peel
