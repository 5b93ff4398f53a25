// Walks the final graph into curves and puts them in a canonical order.
#include <algorithm>
#include <atomic>
#include <numeric>

#include <tbb/parallel_for.h>

#include "engine/curves/assemble.hpp"

namespace peel::detail {
namespace {

// Neighbour lists of the final graph, compressed (CSR) over point ids, each
// list ascending. Built in parallel: counts and slots are claimed atomically,
// then each (short) list is sorted, so the lists do not depend on the threads.
struct Incidence {
    std::vector<std::uint32_t> offset;  // size points+1
    std::vector<PointId> neighbor;      // 2 per edge

    Incidence(std::size_t point_count, std::span<const Edge> edges) : offset(point_count + 1, 0) {
        const auto claim = [](std::uint32_t& slot) {
            return std::atomic_ref<std::uint32_t>(slot).fetch_add(1, std::memory_order_relaxed);
        };
        tbb::parallel_for(std::size_t{0}, edges.size(), [&](std::size_t i) {
            claim(offset[edges[i].a + 1]);
            claim(offset[edges[i].b + 1]);
        });
        std::partial_sum(offset.begin(), offset.end(), offset.begin());
        neighbor.resize(edges.size() * 2);
        std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
        tbb::parallel_for(std::size_t{0}, edges.size(), [&](std::size_t i) {
            neighbor[claim(fill[edges[i].a])] = edges[i].b;
            neighbor[claim(fill[edges[i].b])] = edges[i].a;
        });
        tbb::parallel_for(std::size_t{0}, point_count, [&](std::size_t p) {
            if (offset[p + 1] - offset[p] > 1) std::sort(neighbor.begin() + offset[p], neighbor.begin() + offset[p + 1]);
        });
    }
    std::size_t degree(PointId p) const { return offset[p + 1] - offset[p]; }
};

// Vertices of all curves together: a closed curve has as many as edges, an
// open one one more, and each open curve has two ends of degree other than 2.
std::size_t curve_vertex_count(const Incidence& incidence) {
    std::size_t end_slots = 0;
    for (PointId p = 0; p + 1 < incidence.offset.size(); ++p)
        if (incidence.degree(p) != 2) end_slots += incidence.degree(p);
    return incidence.neighbor.size() / 2 + end_slots / 2;
}

// Builds curves by walking the graph. A vertex of degree 2 lies on one curve:
// marking those visited is enough to walk every path and cycle once (a
// path between two other vertices is walked from the smaller id, and one
// with no vertex of degree 2 between its ends only from there).
class Walker {
public:
    Walker(const Incidence& incidence, Curves& curves)
        : inc_(incidence), visited_(incidence.offset.size() - 1, 0), curves_(curves) {
        curves_.ids.reserve(curve_vertex_count(incidence));
    }

    // Walks every path leaving p (degree != 2) not walked yet, each to the next vertex of degree != 2.
    void walk_paths_from(PointId p) {
        for (std::size_t s = inc_.offset[p]; s < inc_.offset[p + 1]; ++s) {
            const PointId next = inc_.neighbor[s];
            if (inc_.degree(next) == 2 ? !visited_[next] : p < next) walk(p, next, CurveKind::open);
        }
    }

    // Walks the cycle through p (degree 2) unless it was walked.
    void walk_cycle_from(PointId p) {
        if (!visited_[p]) walk(p, inc_.neighbor[inc_.offset[p]], CurveKind::closed);
    }

private:
    // Appends the curve that starts at p and goes on to next.
    void walk(PointId p, PointId next, CurveKind kind) {
        CurveInfo info{kind, curves_.ids.size(), 0, -1, -1};
        curves_.ids.push_back(p);
        if (kind == CurveKind::closed) visited_[p] = 1;
        PointId from = p, at = next;
        while (true) {
            if (at == p && kind == CurveKind::closed) break;
            curves_.ids.push_back(at);
            if (inc_.degree(at) != 2 || at == p) break;
            visited_[at] = 1;
            const std::uint32_t s = inc_.offset[at];
            const PointId onward = inc_.neighbor[s] == from ? inc_.neighbor[s + 1] : inc_.neighbor[s];
            from = at;
            at = onward;
        }
        info.count = curves_.ids.size() - info.first;
        curves_.info.push_back(info);
    }

    const Incidence& inc_;
    std::vector<std::uint8_t> visited_;  // degree-2 vertices already on a curve
    Curves& curves_;
};

// Lexicographic comparison of two curves' coordinate sequences.
bool curve_less(const Curves& curves, std::size_t l, std::size_t r, std::span<const Point> points) {
    if (curves.info[l].kind != curves.info[r].kind) return curves.info[l].kind == CurveKind::closed;
    const auto a = curves.vertices(l), b = curves.vertices(r);
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), [&](PointId p, PointId q) {
        return lex_less(points[p], points[q]);
    });
}

// Puts each curve into its canonical start: closed at the lex-smallest vertex,
// open at the lex-smaller end.
void canonical_start(Curves& curves, std::span<const Point> points) {
    const auto less = [&](PointId p, PointId q) { return lex_less(points[p], points[q]); };
    for (CurveInfo& info : curves.info) {
        auto first = curves.ids.begin() + static_cast<std::ptrdiff_t>(info.first);
        auto last = first + static_cast<std::ptrdiff_t>(info.count);
        if (info.kind == CurveKind::closed)
            std::rotate(first, std::min_element(first, last, less), last);
        else if (less(*(last - 1), *first) || (*(last - 1) == *first && less(*(last - 2), *(first + 1))))
            std::reverse(first, last);
    }
}

// Reorders curves (and their id runs) into the canonical curve order.
Curves sorted_curves(const Curves& curves, std::span<const Point> points) {
    std::vector<std::size_t> order(curves.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t l, std::size_t r) { return curve_less(curves, l, r, points); });
    Curves sorted;
    sorted.ids.reserve(curves.ids.size());
    sorted.info.reserve(curves.size());
    for (std::size_t c : order) {
        CurveInfo info = curves.info[c];
        info.first = sorted.ids.size();
        const auto ids = curves.vertices(c);
        sorted.ids.insert(sorted.ids.end(), ids.begin(), ids.end());
        sorted.info.push_back(info);
    }
    return sorted;
}

// The root of curve c in a union-find forest, halving the path on the way.
std::size_t find_root(std::vector<std::size_t>& root, std::size_t c) {
    while (root[c] != c) {
        root[c] = root[root[c]];
        c = root[c];
    }
    return c;
}

// Sets each curve's component: open curves that share an end (a junction)
// are one piece, named by the smallest curve index in it; a closed curve
// is a piece of its own.
void assign_components(Curves& curves) {
    std::vector<std::pair<PointId, std::size_t>> ends;
    for (std::size_t c = 0; c < curves.size(); ++c) {
        if (curves.info[c].kind != CurveKind::open) continue;
        const auto ids = curves.vertices(c);
        ends.emplace_back(ids.front(), c);
        ends.emplace_back(ids.back(), c);
    }
    std::sort(ends.begin(), ends.end());
    std::vector<std::size_t> root(curves.size());
    std::iota(root.begin(), root.end(), std::size_t{0});
    for (std::size_t k = 1; k < ends.size(); ++k) {
        if (ends[k].first != ends[k - 1].first) continue;
        const std::size_t a = find_root(root, ends[k].second), b = find_root(root, ends[k - 1].second);
        root[std::max(a, b)] = std::min(a, b);  // the smaller index stays the root
    }
    for (std::size_t c = 0; c < curves.size(); ++c) curves.info[c].component = find_root(root, c);
}

}  // namespace

Assembled assemble_curves(std::span<const Point> points, std::span<const PointId> skipped,
                          std::span<const Edge> edges, const std::function<void()>& edges_read) {
    Assembled result;
    {
        // The incidence lists are the largest structure here: freed before the curves are sorted.
        const Incidence incidence(points.size(), edges);
        if (edges_read) edges_read();
        Walker walker(incidence, result.curves);
        std::size_t next_skipped = 0;
        for (PointId p = 0; p < points.size(); ++p) {
            if (next_skipped < skipped.size() && skipped[next_skipped] == p) {
                ++next_skipped;
                continue;
            }
            const std::size_t degree = incidence.degree(p);
            if (degree == 0) result.isolated.push_back(p);
            else if (degree != 2) walker.walk_paths_from(p);
        }
        for (PointId p = 0; p < points.size(); ++p)
            if (incidence.degree(p) == 2) walker.walk_cycle_from(p);
    }
    canonical_start(result.curves, points);
    result.curves = sorted_curves(result.curves, points);
    assign_components(result.curves);
    return result;
}

}  // namespace peel::detail
