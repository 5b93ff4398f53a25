// The streaming path's first pass and the blocks of occupancy cells it lays
// over the input (docs/design.md §streaming): shared by peel and peel-mpi.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/stream/window.hpp"
#include "engine/tile/grid.hpp"
#include "peel/stream.hpp"
#include "peel/types.hpp"

namespace peel::detail::stream {

// What the first pass learns.
struct FirstPass {
    std::size_t points = 0;
    Bounds bounds;
    std::vector<Point> octagon;  // points strictly inside are not hull points
};

// Adds a chunk's points to the count, the bounds and the extremes kept so far.
void add_to_first_pass(std::span<const Point> chunk, FirstPass& pass, std::vector<Point>& extremes);

// Counts the points and finds their bounds and extreme octagon.
FirstPass first_pass(const PointScan& scan);

// The occupancy grid and the blocks of cells laid over it.
struct Blocks {
    Occupancy occupancy;
    std::uint32_t side = 1;  // cells per block side
    std::uint32_t nx = 1;    // blocks per row
    std::uint32_t ny = 1;    // blocks per column
    std::uint32_t halo = 1;  // cells of halo around a block

    std::size_t count() const { return std::size_t{nx} * ny; }
    std::size_t block_of(std::uint32_t x, std::uint32_t y) const { return std::size_t{y / side} * nx + x / side; }
    // The block holding point p.
    std::size_t block_of(const Point& p) const { return block_of(occupancy.grid.column(p.x), occupancy.grid.row(p.y)); }
    // The cells of block b.
    CellRange cells(std::size_t b) const;
    // The range grown by k cells on every side, inside the grid.
    CellRange grown(const CellRange& r, std::uint32_t k) const;
    CellRange all() const { return {0, 0, occupancy.grid.nx, occupancy.grid.ny}; }
    // Calls visit(b) for every block other than `own` whose halo holds cell (x, y).
    template <class Visit>
    void for_each_halo_block(std::uint32_t x, std::uint32_t y, std::size_t own, Visit visit) const {
        const std::uint32_t bx0 = (x > halo ? x - halo : 0) / side;
        const std::uint32_t bx1 = std::min(nx - 1, (x + halo) / side);
        const std::uint32_t by0 = (y > halo ? y - halo : 0) / side;
        const std::uint32_t by1 = std::min(ny - 1, (y + halo) / side);
        for (std::uint32_t by = by0; by <= by1; ++by)
            for (std::uint32_t bx = bx0; bx <= bx1; ++bx)
                if (const std::size_t b = std::size_t{by} * nx + bx; b != own) visit(b);
    }
};

// Points per block from the options.
std::size_t block_points_of(const StreamOptions& options, bool curves);

// Lays the occupancy grid and the blocks over the bounds (no cell marked yet). Throws NotTileable.
Blocks make_blocks(const FirstPass& pass, std::size_t block_points);

// Cuts of the x axis into nesting bands of about band_points points: each
// block column is cut evenly by the points its blocks hold (block_counts: points per block).
std::vector<double> band_cuts(const Blocks& blocks, std::span<const std::uint64_t> block_counts, std::size_t band_points);

// Points per nesting band of a curves run from the memory budget.
std::size_t band_points_of(const StreamOptions& options);

}  // namespace peel::detail::stream
