// The cell grid of the tiled path: points binned into cells, duplicates folded per cell.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "peel/types.hpp"

namespace peel::detail {

// Raised when the input cannot be tiled (collinear, or extents that overflow);
// the pipeline then runs the global path, which is exact for any input.
struct NotTileable : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A uniform grid of rectangular cells over the bounding box.
struct Grid {
    double min_x = 0, min_y = 0, cell_w = 1, cell_h = 1;
    double per_w = 1, per_h = 1;  // 1 / cell_w, 1 / cell_h: cells are defined by this product
    std::uint32_t nx = 1, ny = 1;

    // Column of x (clamped); every point falls into exactly one cell. Monotone
    // in x, so the columns of an interval are the columns of its ends and between.
    std::uint32_t column(double x) const { return clamp_index((x - min_x) * per_w, nx); }
    // Row of y (clamped).
    std::uint32_t row(double y) const { return clamp_index((y - min_y) * per_h, ny); }
    // Cell index of p.
    std::uint32_t cell_of(const Point& p) const { return row(p.y) * nx + column(p.x); }
    std::size_t cell_count() const { return std::size_t{nx} * ny; }

    // Floor of t, clamped to [0, n-1] (t may be huge or negative).
    static std::uint32_t clamp_index(double t, std::uint32_t n) {
        if (!(t > 0)) return 0;
        if (t >= static_cast<double>(n)) return n - 1;
        return static_cast<std::uint32_t>(t);
    }
};

// Axis-aligned bounds of a point set (empty: min > max).
struct Bounds {
    double min_x = INFINITY, min_y = INFINITY, max_x = -INFINITY, max_y = -INFINITY;
    // Grows the bounds to hold p.
    void add(const Point& p) {
        min_x = std::min(min_x, p.x);
        max_x = std::max(max_x, p.x);
        min_y = std::min(min_y, p.y);
        max_y = std::max(max_y, p.y);
    }
    // Grows the bounds to hold b.
    void add(const Bounds& b) {
        min_x = std::min(min_x, b.min_x);
        max_x = std::max(max_x, b.max_x);
        min_y = std::min(min_y, b.min_y);
        max_y = std::max(max_y, b.max_y);
    }
};

// A grid of about target_cells square-ish cells over the bounds. Throws NotTileable.
Grid make_grid(const Bounds& b, double target_cells);

// The bounding box of the points in one cell (empty cells: min > max).
struct CellBox {
    double min_x, min_y, max_x, max_y;
};

// Points sorted by cell, each cell in Hilbert order, without duplicates.
struct CellBins {
    Grid grid;
    std::vector<std::uint32_t> start;  // cell c holds positions [start[c], start[c+1])
    std::vector<CellBox> box;          // per cell: the bounding box of its points
    std::vector<Point> xy;             // coordinates in cell order
    std::vector<PointId> id;           // input ids in cell order (smallest id of each duplicate group)
    std::vector<PointId> duplicates;   // ids folded onto a smaller id, ascending
    bool in_filter_range = false;      // every coordinate is (engine/geometry's in_filter_range)

    bool empty_cell(std::size_t c) const { return start[c] == start[c + 1]; }
};

// The index of (x, y) < n along a Hilbert curve over an n x n grid (n a power
// of two) that starts at (0, 0) and ends at (n - 1, 0).
std::uint64_t hilbert_index(std::uint32_t n, std::uint32_t x, std::uint32_t y);

// Bins points into about points/points_per_cell cells. Throws NotTileable.
CellBins bin_points(std::span<const Point> points, double points_per_cell);

}  // namespace peel::detail
