// Nesting of closed curves by one plane sweep in (x, y) order.
//
// At the lex-smallest vertex v of each closed curve C, the sweep finds the
// curve edge directly below v. If that edge has its curve's interior above
// it, v (and so all of C) lies inside that curve; otherwise C shares that
// curve's parent. The curve owning that edge started earlier in the sweep, so
// its parent is already known. All tests use the exact orientation predicate.
#include <algorithm>
#include <numeric>
#include <set>

#include <tbb/parallel_sort.h>

#include "engine/curves/assemble.hpp"
#include "engine/geometry/orientation.hpp"

namespace peel {
namespace {

// One curve edge, stored by its lex-smaller (lo) and lex-larger (hi) end; the
// coordinates are copied so the sweep does not chase ids through the input.
struct SweepEdge {
    Point lo, hi;
    PointId lo_id, hi_id;
    std::uint32_t curve;
    bool interior_above;
};

// A sweep event: a closed-curve vertex and its flat position in Curves::ids.
struct Event {
    Point at;
    std::uint32_t position;
};

// Orders active edges bottom to top at the sweep position; also compares an
// edge with a probe point (edge below the point).
struct BelowOrder {
    using is_transparent = void;
    const std::vector<SweepEdge>* edges;

    bool operator()(std::uint32_t l, std::uint32_t r) const {
        if (l == r) return false;
        const SweepEdge& a = (*edges)[l];
        const SweepEdge& b = (*edges)[r];
        if (a.lo_id == b.lo_id) return orientation(a.lo, a.hi, b.hi) > 0;
        if (lex_less(b.lo, a.lo)) return orientation(b.lo, b.hi, a.lo) < 0;
        return orientation(a.lo, a.hi, b.lo) > 0;
    }
    bool operator()(std::uint32_t l, const Point& probe) const {
        const SweepEdge& a = (*edges)[l];
        return orientation(a.lo, a.hi, probe) > 0;
    }
    bool operator()(const Point& probe, std::uint32_t r) const {
        const SweepEdge& b = (*edges)[r];
        return orientation(b.lo, b.hi, probe) < 0;
    }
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

// The sweep state: edges indexed by their flat position in Curves::ids.
class NestingSweep {
public:
    NestingSweep(Curves& curves, std::span<const Point> points)
        : curves_(curves), points_(points), active_(BelowOrder{&edges_}) {
        edges_.resize(curves.ids.size());
        handles_.resize(curves.ids.size(), active_.end());
        curve_of_position_.resize(curves.ids.size(), kNotClosed);
        for (std::size_t c = 0; c < curves.size(); ++c)
            if (curves.info[c].kind == CurveKind::closed) add_curve_edges(c);
    }

    // Visits all closed-curve vertices in lex order, assigning depth and parent.
    void run() {
        std::vector<Event> events;
        for (std::size_t j = 0; j < curve_of_position_.size(); ++j)
            if (curve_of_position_[j] != kNotClosed)
                events.push_back(Event{points_[curves_.ids[j]], static_cast<std::uint32_t>(j)});
        tbb::parallel_sort(events.begin(), events.end(),
                           [](const Event& l, const Event& r) { return lex_less(l.at, r.at); });
        for (const Event& e : events) visit(e.position, e.at);
    }

private:
    static constexpr std::uint32_t kNotClosed = ~std::uint32_t{0};

    // Records the edges of closed curve c with their interior side.
    void add_curve_edges(std::size_t c) {
        const CurveInfo& info = curves_.info[c];
        const bool ccw = is_ccw(curves_, c, points_);
        for (std::size_t i = 0; i < info.count; ++i) {
            const PointId from = curves_.ids[info.first + i];
            const PointId to = curves_.ids[info.first + (i + 1) % info.count];
            const bool rightward = lex_less(points_[from], points_[to]);
            const PointId lo = rightward ? from : to, hi = rightward ? to : from;
            edges_[info.first + i] =
                SweepEdge{points_[lo], points_[hi], lo, hi, static_cast<std::uint32_t>(c), rightward == ccw};
            curve_of_position_[info.first + i] = static_cast<std::uint32_t>(c);
        }
    }

    // Sweep event at the vertex in flat position j: close edges, query, open edges.
    void visit(std::size_t j, const Point& at) {
        const std::uint32_t c = curve_of_position_[j];
        const CurveInfo& info = curves_.info[c];
        const std::size_t prev = j == info.first ? info.first + info.count - 1 : j - 1;
        const PointId id = curves_.ids[j];
        for (std::size_t e : {prev, j})
            if (edges_[e].hi_id == id) active_.erase(handles_[e]);
        if (j == info.first) assign_parent(c, at);
        for (std::size_t e : {prev, j})
            if (edges_[e].lo_id == id) handles_[e] = active_.insert(static_cast<std::uint32_t>(e)).first;
    }

    // Sets the parent and depth of curve c from the edge directly below its first vertex.
    void assign_parent(std::uint32_t c, const Point& first_vertex) {
        CurveInfo& info = curves_.info[c];
        auto above = active_.lower_bound(first_vertex);
        if (above == active_.begin()) {
            info.parent = -1;
        } else {
            const SweepEdge& below = edges_[*std::prev(above)];
            const CurveInfo& owner = curves_.info[below.curve];
            info.parent = below.interior_above ? static_cast<int>(below.curve) : owner.parent;
        }
        info.depth = info.parent < 0 ? 0 : curves_.info[static_cast<std::size_t>(info.parent)].depth + 1;
    }

    Curves& curves_;
    std::span<const Point> points_;
    std::vector<SweepEdge> edges_;
    std::set<std::uint32_t, BelowOrder> active_;
    std::vector<std::set<std::uint32_t, BelowOrder>::iterator> handles_;
    std::vector<std::uint32_t> curve_of_position_;
};

}  // namespace

void nest_closed_curves(Curves& curves, std::span<const Point> points) {
    NestingSweep(curves, points).run();
    for (std::size_t c = 0; c < curves.size(); ++c) {
        if (curves.info[c].kind != CurveKind::closed) continue;
        const bool want_ccw = curves.info[c].depth % 2 == 0;
        if (is_ccw(curves, c, points) != want_ccw) reverse_closed(curves, c);
    }
}

}  // namespace peel
