// Walks the final graph into curves and puts them in a canonical order.
#include <algorithm>
#include <numeric>

#include "engine/curves/assemble.hpp"

namespace peel {
namespace {

// Incidence lists of the final graph, compressed (CSR) over point ids.
struct Incidence {
    // One incidence: the neighbour and the index of the edge leading to it.
    struct Slot {
        PointId neighbor;
        std::uint32_t edge;
    };
    std::vector<std::uint32_t> offset;  // size points+1
    std::vector<Slot> slots;            // 2 per edge

    Incidence(std::size_t point_count, std::span<const Edge> edges) : offset(point_count + 1, 0) {
        for (const Edge& e : edges) ++offset[e.a + 1], ++offset[e.b + 1];
        std::partial_sum(offset.begin(), offset.end(), offset.begin());
        slots.resize(edges.size() * 2);
        std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
        for (std::uint32_t i = 0; i < edges.size(); ++i) {
            slots[fill[edges[i].a]++] = Slot{edges[i].b, i};
            slots[fill[edges[i].b]++] = Slot{edges[i].a, i};
        }
    }
    std::size_t degree(PointId p) const { return offset[p + 1] - offset[p]; }
};

// Builds curves by walking unused edges.
class Walker {
public:
    Walker(const Incidence& incidence, std::size_t edge_count, Curves& curves)
        : inc_(incidence), used_(edge_count, 0), curves_(curves) {}

    // Walks every unused edge at p, each until a vertex of degree != 2 (or back to p).
    void walk_all_from(PointId p, CurveKind kind) {
        for (std::size_t s = inc_.offset[p]; s < inc_.offset[p + 1]; ++s)
            if (!used_[inc_.slots[s].edge]) walk(p, s, kind);
    }

private:
    // Appends the curve that starts at p and leaves through incidence slot s.
    void walk(PointId p, std::size_t s, CurveKind kind) {
        CurveInfo info{kind, curves_.ids.size(), 0, -1, -1};
        curves_.ids.push_back(p);
        PointId at = p;
        while (true) {
            used_[inc_.slots[s].edge] = 1;
            at = inc_.slots[s].neighbor;
            if (at == p && kind == CurveKind::closed) break;
            curves_.ids.push_back(at);
            if (inc_.degree(at) != 2 || at == p) break;
            s = unused_slot(at);
        }
        info.count = curves_.ids.size() - info.first;
        curves_.info.push_back(info);
    }

    // The incidence slot at p whose edge is not used yet.
    std::size_t unused_slot(PointId p) const {
        std::size_t s = inc_.offset[p];
        while (used_[inc_.slots[s].edge]) ++s;
        return s;
    }

    const Incidence& inc_;
    std::vector<char> used_;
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

}  // namespace

Assembled assemble_curves(std::span<const Point> points, std::span<const PointId> skipped,
                          std::span<const Edge> edges) {
    Assembled result;
    {
        // The incidence lists are the largest structure here: freed before the curves are sorted.
        const Incidence incidence(points.size(), edges);
        Walker walker(incidence, edges.size(), result.curves);
        std::size_t next_skipped = 0;
        for (PointId p = 0; p < points.size(); ++p) {
            if (next_skipped < skipped.size() && skipped[next_skipped] == p) {
                ++next_skipped;
                continue;
            }
            const std::size_t degree = incidence.degree(p);
            if (degree == 0) result.isolated.push_back(p);
            else if (degree != 2) walker.walk_all_from(p, CurveKind::open);
        }
        for (PointId p = 0; p < points.size(); ++p)
            if (incidence.degree(p) == 2) walker.walk_all_from(p, CurveKind::closed);
    }
    canonical_start(result.curves, points);
    result.curves = sorted_curves(result.curves, points);
    return result;
}

}  // namespace peel
