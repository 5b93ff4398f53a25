// The streaming path's first pass and its blocks.
#include "engine/stream/blocks.hpp"

#include <algorithm>
#include <cmath>

#include "engine/triangulate/hull.hpp"

namespace peel::detail::stream {
namespace {

constexpr double kPointsPerOccupancyCell = 32.0;
constexpr double kOccupancyCellsMax = double(1 << 24);
constexpr std::size_t kBytesPerWindowPoint = 160;  // window memory per point (bins, scratch, choices, CGAL)
constexpr std::size_t kBytesPerCurvePoint = 128;   // with curves: the block's points and edge ends, two blocks at once
constexpr std::size_t kBlockPointsMax = std::size_t{1} << 23;
constexpr double kBlocksMax = 65536;
constexpr std::size_t kBytesPerNestRecord = 56;  // a nesting record, its band read whole, with its columns

}  // namespace

// Adds a chunk's points to the count, the bounds and the extremes kept so far.
void add_to_first_pass(std::span<const Point> chunk, FirstPass& pass, std::vector<Point>& extremes) {
    pass.points += chunk.size();
    for (const Point& p : chunk) pass.bounds.add(p);
    const std::vector<Point> more = extreme_points(chunk);
    extremes.insert(extremes.end(), more.begin(), more.end());
    extremes = extreme_points(extremes);
}

// Counts the points and finds their bounds and extreme octagon.
FirstPass first_pass(const PointScan& scan) {
    FirstPass pass;
    std::vector<Point> extremes;
    scan([&](std::span<const Point> chunk) { add_to_first_pass(chunk, pass, extremes); });
    pass.octagon = convex_ring(extremes);
    return pass;
}

// The cells of block b.
CellRange Blocks::cells(std::size_t b) const {
    const auto bx = static_cast<std::uint32_t>(b % nx);
    const auto by = static_cast<std::uint32_t>(b / nx);
    const Grid& g = occupancy.grid;
    return {bx * side, by * side, std::min(g.nx, (bx + 1) * side), std::min(g.ny, (by + 1) * side)};
}

// The range grown by k cells on every side, inside the grid.
CellRange Blocks::grown(const CellRange& r, std::uint32_t k) const {
    const Grid& g = occupancy.grid;
    return {r.x0 > k ? r.x0 - k : 0, r.y0 > k ? r.y0 - k : 0, std::min(g.nx, r.x1 + k), std::min(g.ny, r.y1 + k)};
}

// Points per block from the options.
std::size_t block_points_of(const StreamOptions& options, bool curves) {
    if (options.block_points > 0) return options.block_points;
    const std::size_t budget = options.memory_mb * (std::size_t{1} << 20) / 2;  // half for the window
    const std::size_t per_point = kBytesPerWindowPoint + (curves ? kBytesPerCurvePoint : 0);
    return std::clamp<std::size_t>(budget / per_point, std::size_t{1} << 16, kBlockPointsMax);
}

// Lays the occupancy grid and the blocks over the bounds.
Blocks make_blocks(const FirstPass& pass, std::size_t block_points) {
    Blocks b;
    const double cells = std::clamp(double(pass.points) / kPointsPerOccupancyCell, 1.0, kOccupancyCellsMax);
    b.occupancy.grid = make_grid(pass.bounds, cells);
    const Grid& g = b.occupancy.grid;
    b.occupancy.clear();
    const double blocks = std::clamp(double(pass.points) / double(block_points), 1.0, kBlocksMax);
    b.side = static_cast<std::uint32_t>(std::max(1.0, std::round(std::sqrt(double(g.cell_count()) / blocks))));
    b.nx = (g.nx + b.side - 1) / b.side;
    b.ny = (g.ny + b.side - 1) / b.side;
    b.halo = std::max<std::uint32_t>(2, b.side / 32);
    return b;
}

// Cuts of the x axis into nesting bands of about band_points points.
std::vector<double> band_cuts(const Blocks& blocks, std::span<const std::uint64_t> block_counts, std::size_t band_points) {
    const Grid& g = blocks.occupancy.grid;
    std::vector<double> cuts;
    for (std::uint32_t bx = 0; bx < blocks.nx; ++bx) {
        std::uint64_t points = 0;
        for (std::uint32_t by = 0; by < blocks.ny; ++by) points += block_counts[std::size_t{by} * blocks.nx + bx];
        const double x0 = g.min_x + double(bx * blocks.side) * g.cell_w;
        const double width = double(blocks.side) * g.cell_w;
        const std::uint64_t parts = std::max<std::uint64_t>(1, (points + band_points - 1) / band_points);
        if (bx > 0) cuts.push_back(x0);
        for (std::uint64_t k = 1; k < parts; ++k) cuts.push_back(x0 + width * double(k) / double(parts));
    }
    std::sort(cuts.begin(), cuts.end());
    return cuts;
}

// Points per nesting band of a curves run from the memory budget.
std::size_t band_points_of(const StreamOptions& options) {
    const std::size_t band_points = options.memory_mb * (std::size_t{1} << 20) / 4 / kBytesPerNestRecord;
    return std::max<std::size_t>(band_points, 1024);
}

}  // namespace peel::detail::stream
