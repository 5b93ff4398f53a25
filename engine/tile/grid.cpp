// Binning by a counting sort over cells, then each cell in Hilbert order with its duplicates folded.
#include "engine/tile/grid.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "engine/geometry/orientation.hpp"

namespace peel::detail {
namespace {

// The bounds of the points and whether every coordinate is in_filter_range.
struct Extent {
    Bounds bounds;
    bool filter_safe = true;

    void add(const Point& p) {
        bounds.add(p);
        filter_safe = filter_safe && in_filter_range(p.x) && in_filter_range(p.y);
    }
    void add(const Extent& e) {
        bounds.add(e.bounds);
        filter_safe = filter_safe && e.filter_safe;
    }
};

// The extent of all points, in one parallel pass.
Extent extent_of(std::span<const Point> points) {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, points.size(), 1 << 16), Extent{},
        [&](const tbb::blocked_range<std::size_t>& r, Extent e) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) e.add(points[i]);
            return e;
        },
        [](Extent a, const Extent& b) { a.add(b); return a; });
}

// Counting sort of ids by cell into bins.xy / bins.id, in parallel over
// fixed chunks of the input; within a cell, ids stay in input order.
void scatter_by_cell(std::span<const Point> points, CellBins& bins) {
    const std::size_t n = points.size(), cells = bins.grid.cell_count();
    const std::size_t chunks = std::clamp<std::size_t>(n / (1 << 18), 1, 16);
    const auto chunk_begin = [&](std::size_t k) { return n * k / chunks; };
    std::vector<std::uint32_t> cell(n);
    std::vector<std::vector<std::uint32_t>> count(chunks, std::vector<std::uint32_t>(cells, 0));
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t k) {
        for (std::size_t i = chunk_begin(k); i < chunk_begin(k + 1); ++i) ++count[k][cell[i] = bins.grid.cell_of(points[i])];
    });
    bins.start.assign(cells + 1, 0);
    std::uint32_t total = 0;
    for (std::size_t c = 0; c < cells; ++c) {
        bins.start[c] = total;
        for (std::size_t k = 0; k < chunks; ++k) {
            const std::uint32_t here = count[k][c];
            count[k][c] = total;  // becomes the chunk's next write position in cell c
            total += here;
        }
    }
    bins.start[cells] = total;
    bins.xy.resize(n);
    bins.id.resize(n);
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t k) {
        for (std::size_t i = chunk_begin(k); i < chunk_begin(k + 1); ++i) {
            const std::uint32_t at = count[k][cell[i]]++;
            bins.xy[at] = points[i];
            bins.id[at] = static_cast<PointId>(i);
        }
    });
}

// The id of a point that repeats an earlier one's coordinates, until compact() drops it.
constexpr PointId kFolded = ~PointId{0};

// Marks every point of xy[begin, end) that repeats one before it with kFolded
// (the first of each group keeps its id): by pairs in a short range, by
// sorting a long one. Returns whether any was marked.
bool fold_repeats(std::span<const Point> xy, std::span<PointId> id, std::uint32_t begin, std::uint32_t end) {
    bool folded = false;
    if (end - begin <= 48) {
        for (std::uint32_t i = begin + 1; i < end; ++i)
            for (std::uint32_t j = begin; j < i; ++j)
                if (id[j] != kFolded && xy[i] == xy[j]) {
                    id[i] = kFolded;
                    folded = true;
                    break;
                }
        return folded;
    }
    std::vector<std::uint32_t> order(end - begin);
    std::iota(order.begin(), order.end(), begin);
    std::sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) {
        const Point &p = xy[l], &q = xy[r];
        if (p.x != q.x) return p.x < q.x;
        if (p.y != q.y) return p.y < q.y;
        return l < r;
    });
    for (std::size_t k = 1; k < order.size(); ++k)
        if (xy[order[k]] == xy[order[k - 1]]) {
            id[order[k]] = kFolded;
            folded = true;
        }
    return folded;
}

// Removes folded entries, recording their ids as duplicates.
void compact(CellBins& bins, std::span<const Point> points) {
    std::vector<char> kept(points.size(), 0);
    for (PointId i : bins.id)
        if (i != kFolded) kept[i] = 1;
    for (PointId i = 0; i < points.size(); ++i)
        if (!kept[i]) bins.duplicates.push_back(i);
    std::size_t out = 0;
    for (std::size_t c = 0; c + 1 < bins.start.size(); ++c) {
        const std::uint32_t b = bins.start[c], e = bins.start[c + 1];
        bins.start[c] = static_cast<std::uint32_t>(out);
        for (std::uint32_t k = b; k < e; ++k)
            if (bins.id[k] != kFolded) {
                bins.xy[out] = bins.xy[k];
                bins.id[out] = bins.id[k];
                ++out;
            }
    }
    bins.start.back() = static_cast<std::uint32_t>(out);
    bins.xy.resize(out);
    bins.id.resize(out);
}

// Orders each cell's points along a Hilbert curve over the cell, in parallel,
// so that the tiles insert them in a path from one side of the cell to the
// other and every point is located a step or two from the one before. The
// sort is stable and repeated coordinates share an index, so each run of one
// index holds a group's ids in input order: the repeats after the first are
// marked kFolded there. Returns whether any was.
bool order_and_fold_cells(CellBins& bins) {
    const Grid& g = bins.grid;
    std::atomic<bool> any_folded{false};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, g.cell_count(), 1024), [&](const auto& cells) {
        // By point of the cell: its Hilbert index (key, then sorted_key in the new
        // order); by index: the next output place (slot).
        std::vector<std::uint32_t> key, slot, sorted_key;
        std::vector<Point> xy;
        std::vector<PointId> id;
        bool folded = false;
        for (std::size_t c = cells.begin(); c != cells.end(); ++c) {
            const std::uint32_t b = bins.start[c], m = bins.start[c + 1] - b;
            if (m < 3) {
                folded |= fold_repeats(bins.xy, bins.id, b, b + m);
                continue;
            }
            std::uint32_t n = 2;
            while (n < 256 && n * n < m) n *= 2;
            const double x0 = g.min_x + double(c % g.nx) * g.cell_w, y0 = g.min_y + double(c / g.nx) * g.cell_h;
            const double fx = n * g.per_w, fy = n * g.per_h, top = n - 1.0;
            key.resize(m);
            for (std::uint32_t k = 0; k < m; ++k) {
                const Point& p = bins.xy[b + k];
                const auto column = std::uint32_t(std::clamp((p.x - x0) * fx, 0.0, top));
                const auto row = std::uint32_t(std::clamp((p.y - y0) * fy, 0.0, top));
                key[k] = static_cast<std::uint32_t>(hilbert_index(n, column, row));  // < n * n <= 65536
            }
            slot.assign(std::size_t(n) * n + 1, 0);  // a stable counting sort by index: n * n <= 4 m
            for (std::uint32_t k : key) ++slot[k + 1];
            std::partial_sum(slot.begin(), slot.end(), slot.begin());
            xy.resize(m);
            id.resize(m);
            sorted_key.resize(m);
            for (std::uint32_t k = 0; k < m; ++k) {
                const std::uint32_t to = slot[key[k]]++;
                xy[to] = bins.xy[b + k];
                id[to] = bins.id[b + k];
                sorted_key[to] = key[k];
            }
            for (std::uint32_t run = 0, next; run < m; run = next) {
                for (next = run + 1; next < m && sorted_key[next] == sorted_key[run];) ++next;
                if (next - run > 1) folded |= fold_repeats(xy, id, run, next);
            }
            std::copy(xy.begin(), xy.end(), bins.xy.begin() + b);
            std::copy(id.begin(), id.end(), bins.id.begin() + b);
        }
        if (folded) any_folded = true;
    });
    return any_folded;
}

// The bounding box of every cell's points, in parallel.
void box_cells(CellBins& bins) {
    bins.box.resize(bins.grid.cell_count());
    tbb::parallel_for(std::size_t{0}, bins.grid.cell_count(), [&](std::size_t c) {
        CellBox b{INFINITY, INFINITY, -INFINITY, -INFINITY};
        for (std::uint32_t k = bins.start[c]; k < bins.start[c + 1]; ++k) {
            const Point& p = bins.xy[k];
            b.min_x = std::min(b.min_x, p.x);
            b.max_x = std::max(b.max_x, p.x);
            b.min_y = std::min(b.min_y, p.y);
            b.max_y = std::max(b.max_y, p.y);
        }
        bins.box[c] = b;
    });
}

}  // namespace

std::uint64_t hilbert_index(std::uint32_t n, std::uint32_t x, std::uint32_t y) {
    std::uint64_t index = 0;
    for (std::uint32_t s = n / 2; s > 0; s /= 2) {
        const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
        index += std::uint64_t(s) * s * ((3 * rx) ^ ry);
        if (ry == 0) {
            if (rx == 1) {
                x = n - 1 - x;
                y = n - 1 - y;
            }
            std::swap(x, y);
        }
    }
    return index;
}

Grid make_grid(const Bounds& b, double target_cells) {
    const double w = b.max_x - b.min_x, h = b.max_y - b.min_y;
    if (!std::isfinite(w) || !std::isfinite(h) || !(w > 0) || !(h > 0))
        throw NotTileable("degenerate or overflowing bounding box");
    const double cell = std::sqrt(w / target_cells * h);
    const double max_side = std::max(1.0, target_cells);
    Grid g;
    g.min_x = b.min_x;
    g.min_y = b.min_y;
    g.nx = static_cast<std::uint32_t>(std::clamp(std::round(w / cell), 1.0, max_side));
    g.ny = static_cast<std::uint32_t>(std::clamp(std::round(h / cell), 1.0, max_side));
    g.cell_w = w / g.nx;
    g.cell_h = h / g.ny;
    g.per_w = 1 / g.cell_w;
    g.per_h = 1 / g.cell_h;
    if (!(g.cell_w > 1e-300) || !(g.cell_h > 1e-300) || !std::isfinite(g.per_w) || !std::isfinite(g.per_h))
        throw NotTileable("cells too small to compute with");
    return g;
}

CellBins bin_points(std::span<const Point> points, double points_per_cell) {
    CellBins bins;
    const Extent extent = extent_of(points);
    bins.grid = make_grid(extent.bounds, std::max(1.0, static_cast<double>(points.size()) / points_per_cell));
    bins.in_filter_range = extent.filter_safe;
    scatter_by_cell(points, bins);
    if (order_and_fold_cells(bins)) compact(bins, points);
    box_cells(bins);
    return bins;
}

}  // namespace peel::detail
