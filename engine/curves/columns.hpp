// Vertical ray shooting over column buckets: the curve edge directly below a
// point, among the edges active there in the (x, y) sweep. Shared by the
// in-memory nesting and the streaming path's band-by-band nesting.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <tbb/parallel_for.h>

#include "engine/geometry/orientation.hpp"
#include "peel/types.hpp"

namespace peel::detail {

constexpr std::uint32_t kNoEdge = ~std::uint32_t{0};

// True when edge (alo, ahi) lies below edge (blo, bhi) where both are active
// (their (x, y) ranges overlap and they do not cross); lo is the lex-smaller end.
inline bool edge_below_edge(const Point& alo, const Point& ahi, const Point& blo, const Point& bhi) {
    if (alo == blo) return orientation(alo, ahi, bhi) > 0;
    if (lex_less(blo, alo)) return orientation(blo, bhi, alo) < 0;
    return orientation(alo, ahi, blo) > 0;
}

// Edges bucketed by the vertical columns of a uniform division of their x
// range; Ends(i) gives edge i's (lo, hi) points.
template <class Ends>
class EdgeColumns {
public:
    // queries: how many points will be looked up. Two columns a lookup: each
    // lookup scans one column, and narrower columns only add entries for the
    // edges that span several (the fill, not the lookups, took the time).
    EdgeColumns(std::size_t edges, Ends ends, std::size_t queries) : ends_(ends) {
        double lo = INFINITY, hi = -INFINITY;
        for (std::size_t i = 0; i < edges; ++i) lo = std::min(lo, ends_(i).first.x), hi = std::max(hi, ends_(i).second.x);
        min_x_ = lo;
        count_ = static_cast<std::uint32_t>(std::clamp<std::size_t>(std::min(2 * queries, edges / 64), 1, 1 << 20));
        width_ = (hi - lo) / count_;
        if (!(width_ > 0) || !std::isfinite(width_)) {
            count_ = 1;
            width_ = 1;
        }
        per_width_ = 1.0 / width_;
        fill(edges);
    }

    // The edge directly below v among those active at v (lo < v < hi), or kNoEdge.
    std::uint32_t below(const Point& v) const {
        std::uint32_t best = kNoEdge;
        const std::uint32_t c = column(v.x);
        for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) {
            const std::uint32_t i = edge_[k];
            const auto [lo, hi] = ends_(i);
            if (!lex_less(lo, v) || !lex_less(v, hi) || orientation(lo, hi, v) <= 0) continue;
            if (best == kNoEdge) {
                best = i;
                continue;
            }
            const auto [best_lo, best_hi] = ends_(best);
            if (edge_below_edge(best_lo, best_hi, lo, hi)) best = i;
        }
        return best;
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
    void fill(std::size_t edges) {
        const std::size_t blocks = std::clamp<std::size_t>(edges / 65536, 1, 8);
        const auto block_edges = [&](std::size_t b) { return std::pair{edges * b / blocks, edges * (b + 1) / blocks}; };
        const auto for_each_column = [&](std::size_t i, auto&& visit) {
            const auto [lo, hi] = ends_(i);
            for (std::uint32_t c = column(lo.x), last = column(hi.x); c <= last; ++c) visit(c);
        };
        std::vector<std::size_t> slot(blocks * count_, 0);  // slot[b * count_ + c]: block b's count in column c, then its next slot
        tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
            const auto [begin, end] = block_edges(b);
            for (std::size_t i = begin; i < end; ++i) for_each_column(i, [&](std::uint32_t c) { ++slot[b * count_ + c]; });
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
                for_each_column(i, [&](std::uint32_t c) { edge_[slot[b * count_ + c]++] = static_cast<std::uint32_t>(i); });
        });
    }

    Ends ends_;
    double min_x_ = 0, width_ = 1, per_width_ = 1;
    std::uint32_t count_ = 1;
    std::vector<std::size_t> start_;
    std::vector<std::uint32_t> edge_;
};

}  // namespace peel::detail
