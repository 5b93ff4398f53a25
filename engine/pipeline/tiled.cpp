// The tiled path: bin into cells, find the global hull, peel tiles in
// parallel, and join the two-shortest choices into the final edges.
#include <algorithm>
#include <atomic>
#include <cmath>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "engine/peel/degree_constraint.hpp"
#include "engine/pipeline/stages.hpp"
#include "engine/tile/grid.hpp"
#include "engine/triangulate/hull.hpp"
#include "engine/triangulate/tile_dt.hpp"

namespace peel {
namespace {

constexpr double kPointsPerCell = 16.0;

// Splits the grid into square blocks of cells holding about tile_points points each.
std::vector<TileRect> make_tiles(const Grid& grid, double tile_points) {
    const auto side = static_cast<std::uint32_t>(std::max(1.0, std::round(std::sqrt(tile_points / kPointsPerCell))));
    std::vector<TileRect> tiles;
    for (std::uint32_t y = 0; y < grid.ny; y += side)
        for (std::uint32_t x = 0; x < grid.nx; x += side)
            tiles.push_back(TileRect{x, y, std::min(grid.nx, x + side), std::min(grid.ny, y + side)});
    return tiles;
}

// The target tile size implied by the options.
double tile_points_of(const Options& options, std::size_t point_count) {
    if (options.tiles > 1) return std::max(1.0, double(point_count) / options.tiles);
    return std::max<double>(1.0, double(options.tile_points));
}

// Sums tile counts across threads.
struct Totals {
    std::atomic<std::size_t> delaunay_edges{0}, step1_edges{0}, triangulated{0};
    void add(const TileCounts& c) {
        delaunay_edges += c.delaunay_edges, step1_edges += c.step1_edges, triangulated += c.triangulated;
    }
};

}  // namespace

void run_tiled(std::span<const Point> points, const Options& options, Reconstruction& r, StageClock& clock) {
    if (points.size() < 3) throw NotTileable("too few points");
    const CellBins bins = bin_points(points, kPointsPerCell);
    r.duplicates = bins.duplicates;
    r.stats.duplicates = r.duplicates.size();
    r.stats.vertices = bins.xy.size();
    const HullEdges hull = global_hull(bins);
    clock.lap("bin+hull");

    const std::vector<TileRect> tiles = make_tiles(bins.grid, tile_points_of(options, points.size()));
    ShortestTwo shortest(points.size());
    tbb::enumerable_thread_specific<TileScratch> scratch(
        [&] { return TileScratch(bins.grid.cell_count(), bins.xy.size()); });
    Totals totals;
    tbb::parallel_for(std::size_t{0}, tiles.size(), [&](std::size_t t) {
        totals.add(peel_tile(bins, hull, points, tiles[t], scratch.local(), shortest));
    });
    r.stats.tiles = tiles.size();
    r.stats.delaunay_edges = totals.delaunay_edges;
    r.stats.step1_edges = totals.step1_edges;
    r.stats.triangulated_points = totals.triangulated;
    clock.lap("tiles");

    r.edges = mutual_edges(shortest);
    clock.lap("join");
}

}  // namespace peel
