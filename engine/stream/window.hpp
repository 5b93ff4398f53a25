// One window of the streaming path: a block's points and the points around
// it, triangulated by the tiled engine, with every owned star checked global.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/tile/grid.hpp"
#include "peel/types.hpp"

namespace peel::detail::stream {

// A rectangle of occupancy cells [x0, x1) x [y0, y1).
struct CellRange {
    std::uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;

    bool empty() const { return x0 >= x1 || y0 >= y1; }
    bool contains(std::uint32_t x, std::uint32_t y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
    bool contains(const CellRange& r) const { return r.x0 >= x0 && r.x1 <= x1 && r.y0 >= y0 && r.y1 <= y1; }
    // The smallest range holding both.
    CellRange joined(const CellRange& r) const {
        if (empty()) return r;
        if (r.empty()) return *this;
        return {std::min(x0, r.x0), std::min(y0, r.y0), std::max(x1, r.x1), std::max(y1, r.y1)};
    }
    bool operator==(const CellRange&) const = default;
};

// A coarse grid over the whole input with the number of points in every cell:
// what the streaming path knows of the points outside a window.
struct Occupancy {
    Grid grid;
    std::vector<std::uint64_t> bits;  // one bit a cell, set when a point lies in it (a bit set stays in cache)

    std::size_t cell(std::uint32_t x, std::uint32_t y) const { return std::size_t{y} * grid.nx + x; }
    // Sizes the bit set for the grid, every cell empty.
    void clear() { bits.assign((grid.cell_count() + 63) / 64, 0); }
    void mark(std::size_t c) { bits[c / 64] |= std::uint64_t{1} << (c % 64); }
    bool occupied(std::size_t c) const { return (bits[c / 64] >> (c % 64)) & 1; }
};

// The occupancy cells a window holds every point of: a rectangle and single cells beyond it.
struct LoadedCells {
    CellRange base;
    std::vector<std::size_t> extra;  // sorted cell indices outside base
    std::vector<std::uint64_t> bits;  // extra as one bit per occupancy cell (see index), or empty

    // Builds the bit set of the extra cells: every point of a window's lists is tested against it.
    void index(const Occupancy& o) {
        bits.assign(extra.empty() ? 0 : (o.grid.cell_count() + 63) / 64, 0);
        for (std::size_t c : extra) bits[c / 64] |= std::uint64_t{1} << (c % 64);
    }
    bool contains(const Occupancy& o, std::uint32_t x, std::uint32_t y) const {
        if (base.contains(x, y)) return true;
        if (extra.empty()) return false;
        const std::size_t c = o.cell(x, y);
        if (!bits.empty()) return (bits[c / 64] >> (c % 64)) & 1;
        return std::binary_search(extra.begin(), extra.end(), c);
    }
};

// The global hull: its edges as sorted input-id pairs, and its vertices.
struct GlobalHull {
    std::vector<Edge> edges;
    std::vector<Point> vertices;
};

// The points of a window, with their input ids; own marks the block's points,
// check those whose stars this window decides (the block's, less those decided before).
struct Window {
    std::vector<Point> xy;
    std::vector<PointId> id;
    std::vector<std::uint8_t> own;
    std::vector<std::uint8_t> check;
    LoadedCells loaded;  // every input point in these cells is in the window
};

// A decided vertex's choice of a G-neighbour in another block (Step 2 across blocks).
struct CrossChoice {
    PointId from, to;  // input ids
    Point from_xy, to_xy;
};

// What peel_window found.
struct WindowOutcome {
    std::vector<Edge> edges;          // final: between block vertices decided here, chosen at both ends
    std::vector<Edge> deferred;       // a decided vertex's choice of a block vertex decided in another window
    std::vector<Point> edge_xy;       // with coordinates: the ends of each edge, then of each deferred choice,
    std::vector<Point> deferred_xy;   //   in the edge's id order (a, b)
    std::vector<PointId> duplicates_of_block;  // with coordinates: the checked duplicates' ids
    std::vector<CrossChoice> cross;   // decided vertices' choices of vertices outside the block
    std::vector<PointId> failed;      // checked vertices (input ids, ascending) whose stars reach past the window
    std::vector<std::size_t> needed;  // unloaded occupied cells their stars reach (sorted)
    std::vector<std::size_t> reach;   // every occupied cell their stars' circumdisks reach (sorted)
    std::size_t decided = 0, duplicates = 0, tiles = 0, triangulated = 0;
};

// Triangulates the window with the tiled engine (tiles of about tile_points
// points) and checks every owned star against the occupancy and the global
// hull; with_coordinates also gives the edges' coordinates and the duplicates.
// Throws NotTileable on degenerate windows.
WindowOutcome peel_window(const Window& window, const Occupancy& occupancy, const GlobalHull& hull,
                          double tile_points, bool with_coordinates = false);

}  // namespace peel::detail::stream
