// One tile of the tiled path: a local triangulation grown until the star of
// every vertex the tile owns is certified global, then Step 1 and the
// two-shortest choice of Step 2 for those vertices (docs/design.md, "The tiled path").
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/geometry/disk.hpp"
#include "engine/prune/degree_constraint.hpp"
#include "engine/tile/grid.hpp"
#include "engine/triangulate/hull.hpp"
#include "engine/triangulate/star_summary.hpp"
#include "engine/triangulate/tile_triangulation.hpp"

namespace peel::detail {

// A block of cells [x0, x1) x [y0, y1); the tile owns the points in them.
struct TileRect {
    std::uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Points per cell of the tiled path's grid.
constexpr double kPointsPerCell = 16.0;

// Splits the cells of `within` into square blocks of cells holding about tile_points points each.
std::vector<TileRect> make_tiles(TileRect within, double tile_points);
// Splits the whole grid so.
inline std::vector<TileRect> make_tiles(const Grid& grid, double tile_points) {
    return make_tiles(TileRect{0, 0, grid.nx, grid.ny}, tile_points);
}

// Per-thread scratch: which cells (wholly) and which points the current tile has inserted.
class TileScratch {
public:
    TileScratch(std::size_t cell_count, std::size_t point_count) : cell_(cell_count, 0), point_(point_count, 0) {}
    // Starts a new tile: forgets all insertions in O(1).
    void next_tile() {
        if (++epoch_ == 0) {
            std::fill(cell_.begin(), cell_.end(), 0);
            std::fill(point_.begin(), point_.end(), 0);
            epoch_ = 1;
        }
    }
    bool cell_inserted(std::size_t c) const { return cell_[c] == epoch_; }
    void mark_cell(std::size_t c) { cell_[c] = epoch_; }
    bool point_inserted(std::size_t position) const { return point_[position] == epoch_; }
    void mark_point(std::size_t position) { point_[position] = epoch_; }
    SpacingHistogram spacing;  // this thread's shortest-edge histogram, merged after the tiles
    TileTriangulation triangulation;  // the current tile's; its memory serves the next tile

private:
    std::vector<std::uint32_t> cell_;
    std::vector<std::uint32_t> point_;  // by position in the cell bins
    std::uint32_t epoch_ = 0;
};

// What one tile did, summed into the run statistics.
struct TileCounts {
    std::size_t triangulated = 0;      // points in its local triangulation
    std::size_t delaunay_edges = 0;    // global Delaunay edges whose smaller end it owns
    std::size_t step1_edges = 0;       // of those, the ones Step 1 keeps
    std::size_t rounds = 0;            // certification rounds that inserted points
    std::size_t flowers = 0;           // owned vertices whose star passes the flower test
};

// Checks, for the streaming path's windows, that a star certified against the
// window's points is a global star: no circumdisk of its faces reaches a point
// outside the window, and its edges on the window's hull are global hull edges.
// Called concurrently from several tiles; each face once per tile.
class StarCheck {
public:
    virtual ~StarCheck() = default;
    // True when the star of the vertex at this bin position must be global.
    virtual bool checks(PointId position) const = 0;
    // True when a finite face of such a star, by its padded circumdisk, is global.
    virtual bool face(const Disk& disk) const = 0;
    // True when an edge of such a star on the window's hull (bin positions) is a global hull edge.
    virtual bool hull_edge(PointId p, PointId q) const = 0;
    // Receives the verdict on the star of a checked vertex.
    virtual void star(PointId position, bool global) const = 0;
    // Receives the padded circumdisk of every finite face of a star that is not global.
    virtual void failed_star_face(const Disk& disk) const = 0;
};

// Decides the owned vertices of a tile, writing their two shortest G-neighbours
// into shortest and their star facts into summary; with a star check, only
// the owned vertices it checks are decided. Vertices are bin positions (spatially coherent memory); each
// is owned by exactly one tile, so tiles never write the same entry. Throws
// NotTileable when geometry overflows doubles. With a star check, the stars it
// checks are handed to it once certified.
TileCounts peel_tile(const CellBins& bins, const HullEdges& hull, TileRect tile, TileScratch& scratch,
                     ShortestTwo& shortest, StarSummary& summary, const StarCheck* check = nullptr);

}  // namespace peel::detail
