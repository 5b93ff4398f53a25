// Binning by a counting sort over cells, then duplicate folding inside each cell.
#include "engine/tile/grid.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace peel {
namespace {

// Axis-aligned bounds of a point set.
struct Bounds {
    double min_x = INFINITY, min_y = INFINITY, max_x = -INFINITY, max_y = -INFINITY;
    void add(const Point& p) {
        min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
        min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
    }
    void add(const Bounds& b) {
        min_x = std::min(min_x, b.min_x), max_x = std::max(max_x, b.max_x);
        min_y = std::min(min_y, b.min_y), max_y = std::max(max_y, b.max_y);
    }
};

// Bounds of all points, in parallel.
Bounds bounds_of(std::span<const Point> points) {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, points.size(), 1 << 16), Bounds{},
        [&](const tbb::blocked_range<std::size_t>& r, Bounds b) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) b.add(points[i]);
            return b;
        },
        [](Bounds a, const Bounds& b) { a.add(b); return a; });
}

// A grid of about target_cells cells over the bounds.
Grid make_grid(const Bounds& b, double target_cells) {
    const double w = b.max_x - b.min_x, h = b.max_y - b.min_y;
    if (!std::isfinite(w) || !std::isfinite(h) || !(w > 0) || !(h > 0))
        throw NotTileable("degenerate or overflowing bounding box");
    const double cell = std::sqrt(w / target_cells * h);
    const double max_side = std::max(1.0, target_cells);
    Grid g;
    g.min_x = b.min_x, g.min_y = b.min_y;
    g.nx = static_cast<std::uint32_t>(std::clamp(std::round(w / cell), 1.0, max_side));
    g.ny = static_cast<std::uint32_t>(std::clamp(std::round(h / cell), 1.0, max_side));
    g.cell_w = w / g.nx, g.cell_h = h / g.ny;
    if (!(g.cell_w > 1e-300) || !(g.cell_h > 1e-300) || !std::isfinite(g.cell_w) || !std::isfinite(g.cell_h))
        throw NotTileable("cells too small to compute with");
    return g;
}

// Counting sort of ids by cell into bins.xy / bins.id.
void scatter_by_cell(std::span<const Point> points, CellBins& bins) {
    std::vector<std::uint32_t> cell(points.size());
    tbb::parallel_for(std::size_t{0}, points.size(), [&](std::size_t i) { cell[i] = bins.grid.cell_of(points[i]); });
    bins.start.assign(bins.grid.cell_count() + 1, 0);
    for (std::uint32_t c : cell) ++bins.start[c + 1];
    std::partial_sum(bins.start.begin(), bins.start.end(), bins.start.begin());
    std::vector<std::uint32_t> fill(bins.start.begin(), bins.start.end() - 1);
    bins.xy.resize(points.size());
    bins.id.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        const std::uint32_t at = fill[cell[i]]++;
        bins.xy[at] = points[i];
        bins.id[at] = static_cast<PointId>(i);
    }
}

// Sorts one cell by (x, y, id) and marks repeated coordinates with kFolded.
constexpr PointId kFolded = ~PointId{0};
bool fold_cell(CellBins& bins, std::size_t c) {
    const std::uint32_t b = bins.start[c], e = bins.start[c + 1];
    if (e - b < 2) return false;
    std::vector<std::uint32_t> order(e - b);
    std::iota(order.begin(), order.end(), b);
    std::sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) {
        const Point &p = bins.xy[l], &q = bins.xy[r];
        if (p.x != q.x) return p.x < q.x;
        if (p.y != q.y) return p.y < q.y;
        return bins.id[l] < bins.id[r];
    });
    bool folded = false;
    for (std::size_t k = 1; k < order.size(); ++k)
        if (bins.xy[order[k]] == bins.xy[order[k - 1]]) bins.id[order[k]] = kFolded, folded = true;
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
            if (bins.id[k] != kFolded) bins.xy[out] = bins.xy[k], bins.id[out] = bins.id[k], ++out;
    }
    bins.start.back() = static_cast<std::uint32_t>(out);
    bins.xy.resize(out), bins.id.resize(out);
}

}  // namespace

CellBins bin_points(std::span<const Point> points, double points_per_cell) {
    CellBins bins;
    bins.grid = make_grid(bounds_of(points), std::max(1.0, static_cast<double>(points.size()) / points_per_cell));
    scatter_by_cell(points, bins);
    std::atomic<bool> any_folded{false};
    tbb::parallel_for(std::size_t{0}, bins.grid.cell_count(), [&](std::size_t c) {
        if (fold_cell(bins, c)) any_folded = true;
    });
    if (any_folded) compact(bins, points);
    return bins;
}

}  // namespace peel
