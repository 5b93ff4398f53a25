// A window through the tiled engine, with the star check that makes its
// owned stars global (or says which cells to load first).
#include "engine/stream/window.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "engine/geometry/orientation.hpp"
#include "engine/prune/degree_constraint.hpp"
#include "engine/triangulate/certified_tile.hpp"
#include "engine/triangulate/hull.hpp"

namespace peel::detail::stream {
namespace {

// The window's input ids, block flags and check flags by bin position, in one
// pass: the tiles, the star check and the choices read them by position, and
// the window's own order is the input's (random in space).
struct ByPosition {
    std::vector<PointId> id;
    std::vector<std::uint8_t> own, check;

    ByPosition(const CellBins& bins, const Window& window)
        : id(bins.xy.size()), own(bins.xy.size()), check(bins.xy.size()) {
        tbb::parallel_for(std::size_t{0}, bins.xy.size(), [&](std::size_t k) {
            id[k] = window.id[bins.id[k]];
            own[k] = window.own[bins.id[k]];
            check[k] = window.check[bins.id[k]];
        });
    }
};

// The star check of one window: a face is global when its padded circumdisk
// reaches no occupied cell outside the loaded ones; an edge on the window's
// hull when it is a global hull edge. Otherwise it records the cells to load:
// the cells the disk reaches, or those of the global hull vertices beyond the edge.
class WindowCheck final : public StarCheck {
public:
    WindowCheck(const Window& window, const CellBins& bins, const ByPosition& at, const Occupancy& occupancy,
                const GlobalHull& hull)
        : window_(window), bins_(bins), at_(at), occupancy_(occupancy), hull_(hull), failed_(bins.xy.size(), 0) {}

    bool checks(PointId position) const override { return at_.check[position] != 0; }

    bool face(const Disk& d) const override {
        if (window_.loaded.base.contains(range_of(d))) return true;
        const std::vector<std::size_t> reached = occupied_cells_reached(d, false);
        record(reached, needed_);
        return reached.empty();
    }

    void failed_star_face(const Disk& d) const override { record(occupied_cells_reached(d, true), reach_); }

    bool hull_edge(PointId p, PointId q) const override {
        const Edge e = make_edge(at_.id[p], at_.id[q]);
        if (std::binary_search(hull_.edges.begin(), hull_.edges.end(), e)) return true;
        const Point &pp = bins_.xy[p], &qq = bins_.xy[q];
        std::vector<std::size_t> cells;
        for (const Point& s : hull_.vertices) {
            const std::uint32_t x = occupancy_.grid.column(s.x), y = occupancy_.grid.row(s.y);
            if (beyond_hull_edge(pp, qq, s) && !window_.loaded.contains(occupancy_, x, y))
                cells.push_back(occupancy_.cell(x, y));
        }
        if (cells.empty()) throw std::logic_error("window hull edge off the global hull with every hull vertex loaded");
        record(cells, needed_);
        return false;
    }

    // Each vertex is owned by one tile, so the writes never meet.
    void star(PointId position, bool global) const override { failed_[position] = !global; }

    // True when the checked vertex at this position has a star that reaches past the window.
    bool failed(PointId position) const { return failed_[position] != 0; }

    // The cells to load, sorted, without repeats.
    std::vector<std::size_t> needed() const { return sorted_unique(needed_); }

    // The occupied cells the failed stars' circumdisks reach, loaded or not, sorted, without repeats.
    std::vector<std::size_t> reach() const { return sorted_unique(reach_); }

private:
    static std::vector<std::size_t> sorted_unique(std::vector<std::size_t> cells) {
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        return cells;
    }

    // The occupancy cells the disk's bounding box covers.
    CellRange range_of(const Disk& d) const {
        const Grid& g = occupancy_.grid;
        return {g.column(d.cx - d.r), g.row(d.cy - d.r), g.column(d.cx + d.r) + 1, g.row(d.cy + d.r) + 1};
    }

    // The occupied cells the disk reaches: all of them, or only those not loaded.
    std::vector<std::size_t> occupied_cells_reached(const Disk& d, bool loaded_too) const {
        const CellRange range = range_of(d);
        std::vector<std::size_t> reached;
        for (std::uint32_t y = range.y0; y < range.y1; ++y)
            for (std::uint32_t x = range.x0; x < range.x1; ++x)
                if (occupancy_.occupied(occupancy_.cell(x, y)) &&
                    (loaded_too || !window_.loaded.contains(occupancy_, x, y)) && disk_reaches_cell(d, x, y))
                    reached.push_back(occupancy_.cell(x, y));
        return reached;
    }

    // True unless the disk surely misses cell (x, y) (its rectangle, padded by a cell's rounding).
    bool disk_reaches_cell(const Disk& d, std::uint32_t x, std::uint32_t y) const {
        const Grid& g = occupancy_.grid;
        const double pad_x = g.cell_w * 1e-6, pad_y = g.cell_h * 1e-6;
        // The first and last columns and rows hold everything beyond the grid too (clamping).
        const double lo_x = x == 0 ? -INFINITY : g.min_x + x * g.cell_w - pad_x;
        const double hi_x = x + 1 == g.nx ? INFINITY : g.min_x + (x + 1) * g.cell_w + pad_x;
        const double lo_y = y == 0 ? -INFINITY : g.min_y + y * g.cell_h - pad_y;
        const double hi_y = y + 1 == g.ny ? INFINITY : g.min_y + (y + 1) * g.cell_h + pad_y;
        return disk_reaches_box(d, lo_x, lo_y, hi_x, hi_y);
    }

    // Adds cells to one of the lists the tiles share.
    void record(const std::vector<std::size_t>& cells, std::vector<std::size_t>& list) const {
        if (cells.empty()) return;
        std::lock_guard lock(mutex_);
        list.insert(list.end(), cells.begin(), cells.end());
    }

    const Window& window_;
    const CellBins& bins_;
    const ByPosition& at_;
    const Occupancy& occupancy_;
    const GlobalHull& hull_;
    mutable std::mutex mutex_;
    mutable std::vector<std::size_t> needed_;  // unloaded cells that failing faces and hull edges reach
    mutable std::vector<std::size_t> reach_;   // every occupied cell the failed stars' faces reach
    mutable std::vector<std::uint8_t> failed_;  // by bin position
};

// True when some point of the tile's cells is checked in this window.
bool tile_has_checked(const CellBins& bins, const ByPosition& at, const TileRect& t) {
    for (std::uint32_t y = t.y0; y < t.y1; ++y)
        for (std::uint32_t k = bins.start[y * bins.grid.nx + t.x0]; k < bins.start[y * bins.grid.nx + t.x1]; ++k)
            if (at.check[k]) return true;
    return false;
}

// The smallest block of cells holding every checked point; none when no point is checked.
std::optional<TileRect> checked_cells(const CellBins& bins, const ByPosition& at) {
    TileRect box{bins.grid.nx, bins.grid.ny, 0, 0};
    for (std::uint32_t y = 0; y < bins.grid.ny; ++y)
        for (std::uint32_t x = 0; x < bins.grid.nx; ++x) {
            const std::uint32_t c = y * bins.grid.nx + x;
            for (std::uint32_t k = bins.start[c]; k < bins.start[c + 1]; ++k)
                if (at.check[k]) {
                    box = TileRect{std::min(box.x0, x), std::min(box.y0, y), std::max(box.x1, x + 1), std::max(box.y1, y + 1)};
                    break;
                }
        }
    if (box.x1 == 0) return std::nullopt;
    return box;
}

// The tiles that hold checked points, laid over the cells that do (a window's
// halo lies around its block: tiles aligned with the block triangulate less of it).
std::vector<TileRect> checked_tiles(const CellBins& bins, const ByPosition& at, double tile_points) {
    const std::optional<TileRect> box = checked_cells(bins, at);
    std::vector<TileRect> tiles;
    if (!box) return tiles;
    for (const TileRect& t : make_tiles(*box, tile_points))
        if (tile_has_checked(bins, at, t)) tiles.push_back(t);
    return tiles;
}

// Runs the tiles in parallel; returns the points they triangulated.
std::size_t run_tiles(const CellBins& bins, const HullEdges& hull, const std::vector<TileRect>& tiles,
                      const WindowCheck& check, ShortestTwo& shortest) {
    StarSummary summary;
    summary.prepare(StarNeeds{}, bins.xy.size());
    std::atomic<std::size_t> triangulated{0};
    tbb::enumerable_thread_specific<TileScratch> scratch(
        [&] { return TileScratch(bins.grid.cell_count(), bins.xy.size()); });
    tbb::parallel_for(std::size_t{0}, tiles.size(), [&](std::size_t t) {
        triangulated += peel_tile(bins, hull, tiles[t], scratch.local(), shortest, summary, &check).triangulated;
    });
    return triangulated;
}

// Appends the coordinates of p and q in the id order of their edge.
void push_ends(std::vector<Point>& xy, PointId p, const Point& p_xy, PointId q, const Point& q_xy) {
    xy.push_back(p < q ? p_xy : q_xy);
    xy.push_back(p < q ? q_xy : p_xy);
}

// Sorts the choices of the decided vertices at bin positions [begin, end)
// into final edges, deferred and cross-block ones; lists the failed vertices.
void collect_range(const CellBins& bins, const ByPosition& at, const WindowCheck& check, const ShortestTwo& shortest,
                   PointId begin, PointId end, bool with_xy, WindowOutcome& out) {
    const auto decided = [&](PointId k) { return check.checks(k) && !check.failed(k); };
    for (PointId k = begin; k < end; ++k) {
        if (!check.checks(k)) continue;
        if (check.failed(k)) {
            out.failed.push_back(at.id[k]);
            continue;
        }
        ++out.decided;
        for (PointId c : {shortest.first(k), shortest.second(k)}) {
            if (c == ShortestTwo::kNone) continue;
            if (!at.own[c]) {
                out.cross.push_back(CrossChoice{at.id[k], at.id[c], bins.xy[k], bins.xy[c]});
            } else if (!decided(c)) {
                out.deferred.push_back(make_edge(at.id[k], at.id[c]));
                if (with_xy) push_ends(out.deferred_xy, at.id[k], bins.xy[k], at.id[c], bins.xy[c]);
            } else if (at.id[k] < at.id[c] && shortest.keeps(c, k)) {
                out.edges.push_back(Edge{at.id[k], at.id[c]});
                if (with_xy) {
                    out.edge_xy.push_back(bins.xy[k]);
                    out.edge_xy.push_back(bins.xy[c]);
                }
            }
        }
    }
}

// collect_range over all positions, in parallel chunks joined in position order.
void collect_choices(const CellBins& bins, const ByPosition& at, const WindowCheck& check,
                     const ShortestTwo& shortest, bool with_xy, WindowOutcome& out) {
    constexpr std::size_t kChunk = 1 << 16;
    std::vector<WindowOutcome> parts((bins.xy.size() + kChunk - 1) / kChunk);
    tbb::parallel_for(std::size_t{0}, parts.size(), [&](std::size_t p) {
        const auto end = static_cast<PointId>(std::min(bins.xy.size(), (p + 1) * kChunk));
        collect_range(bins, at, check, shortest, static_cast<PointId>(p * kChunk), end, with_xy, parts[p]);
    });
    for (const WindowOutcome& part : parts) {
        out.failed.insert(out.failed.end(), part.failed.begin(), part.failed.end());
        out.cross.insert(out.cross.end(), part.cross.begin(), part.cross.end());
        out.deferred.insert(out.deferred.end(), part.deferred.begin(), part.deferred.end());
        out.edges.insert(out.edges.end(), part.edges.begin(), part.edges.end());
        out.edge_xy.insert(out.edge_xy.end(), part.edge_xy.begin(), part.edge_xy.end());
        out.deferred_xy.insert(out.deferred_xy.end(), part.deferred_xy.begin(), part.deferred_xy.end());
        out.decided += part.decided;
    }
    std::sort(out.failed.begin(), out.failed.end());
}

}  // namespace

WindowOutcome peel_window(const Window& window, const Occupancy& occupancy, const GlobalHull& global,
                          double tile_points, bool with_coordinates) {
    const CellBins bins = bin_points(window.xy, kPointsPerCell);
    const HullEdges hull = global_hull(bins);  // the window's own hull; the check compares with the global one
    WindowOutcome out;
    const ByPosition at(bins, window);
    const std::vector<TileRect> tiles = checked_tiles(bins, at, tile_points);
    const WindowCheck check(window, bins, at, occupancy, global);
    ShortestTwo shortest(bins.xy.size());
    out.triangulated = run_tiles(bins, hull, tiles, check, shortest);
    out.tiles = tiles.size();
    out.needed = check.needed();
    out.reach = check.reach();
    collect_choices(bins, at, check, shortest, with_coordinates, out);
    for (PointId d : bins.duplicates) {
        out.duplicates += window.check[d];
        if (with_coordinates && window.check[d]) out.duplicates_of_block.push_back(window.id[d]);
    }
    return out;
}

}  // namespace peel::detail::stream
