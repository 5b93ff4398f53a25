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
#include "engine/curves/columns.hpp"
#include "engine/geometry/orientation.hpp"

namespace peel::detail {
namespace {

// One closed-curve edge, by its lex-smaller (lo) and lex-larger (hi) end.
struct CurveEdge {
    PointId lo, hi;
    std::uint32_t curve;
    bool interior_above;
};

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

}  // namespace

void nest_closed_curves(Curves& curves, std::span<const Point> points) {
    const std::vector<CurveEdge> edges = closed_curve_edges(curves, points);
    if (edges.empty()) return;
    std::vector<std::uint32_t> closed, below_first(curves.size(), kNoEdge);
    for (std::uint32_t c = 0; c < curves.size(); ++c)
        if (curves.info[c].kind == CurveKind::closed) closed.push_back(c);
    const auto ends = [&](std::size_t i) { return std::pair<const Point&, const Point&>{points[edges[i].lo], points[edges[i].hi]}; };
    const EdgeColumns columns(edges.size(), ends, closed.size());
    tbb::parallel_for(std::size_t{0}, closed.size(), [&](std::size_t k) {
        below_first[closed[k]] = columns.below(points[curves.vertices(closed[k])[0]]);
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

}  // namespace peel::detail
