// The streaming path: a first pass learns the bounds, a second bins the points
// into per-block page lists with halos; blocks are then peeled one window at a
// time in row order, and their final edges merged from sorted runs, or joined
// into curves as they come (curve_feed, curve_store).
#include "peel/stream.hpp"

#include <algorithm>
#include <numeric>
#include <optional>
#include <iterator>
#include <stdexcept>

#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_group.h>

#include "engine/pipeline/arena.hpp"
#include "engine/pipeline/stages.hpp"
#include "engine/prune/edge_sort.hpp"
#include "engine/stream/curve_feed.hpp"
#include "engine/stream/curve_store.hpp"
#include "engine/stream/spill.hpp"
#include "engine/stream/window.hpp"
#include "engine/tile/grid.hpp"
#include "engine/triangulate/certified_tile.hpp"
#include "engine/triangulate/hull.hpp"

namespace peel {
namespace stream {
namespace {

constexpr double kPointsPerOccupancyCell = 32.0;
constexpr double kOccupancyCellsMax = double(1 << 24);
constexpr std::size_t kCandidatesFirstCap = std::size_t{1} << 20;  // hull candidates kept before reducing
constexpr std::size_t kBytesPerWindowPoint = 160;  // window memory per point (bins, scratch, choices, CGAL)
constexpr std::size_t kBytesPerCurvePoint = 128;   // with curves: the block's points and edge ends, two blocks at once
constexpr std::size_t kBlockPointsMax = std::size_t{1} << 23;
constexpr std::size_t kPageBufferBytes = std::size_t{64} << 20;  // all page buffers of the spill together
constexpr double kBlocksMax = 65536;
constexpr std::size_t kBytesPerNestRecord = 56;  // a nesting record, its band read whole, with its columns

// What the first pass learns.
struct FirstPass {
    std::size_t points = 0;
    Bounds bounds;
    std::vector<Point> octagon;  // points strictly inside are not hull points
};

// Counts the points and finds their bounds and extreme octagon.
FirstPass first_pass(const PointScan& scan) {
    FirstPass pass;
    std::vector<Point> extremes;
    scan([&](std::span<const Point> chunk) {
        pass.points += chunk.size();
        for (const Point& p : chunk) pass.bounds.add(p);
        const std::vector<Point> more = extreme_points(chunk);
        extremes.insert(extremes.end(), more.begin(), more.end());
        extremes = extreme_points(extremes);
    });
    pass.octagon = convex_ring(extremes);
    return pass;
}

// The occupancy grid and the blocks of cells laid over it.
struct Blocks {
    Occupancy occupancy;
    std::uint32_t side = 1;       // cells per block side
    std::uint32_t nx = 1, ny = 1;  // blocks per row and column
    std::uint32_t halo = 1;       // cells of halo around a block

    std::size_t count() const { return std::size_t{nx} * ny; }
    std::size_t block_of(std::uint32_t x, std::uint32_t y) const { return std::size_t{y / side} * nx + x / side; }
    // The cells of block b.
    CellRange cells(std::size_t b) const {
        const auto bx = static_cast<std::uint32_t>(b % nx), by = static_cast<std::uint32_t>(b / nx);
        const Grid& g = occupancy.grid;
        return {bx * side, by * side, std::min(g.nx, (bx + 1) * side), std::min(g.ny, (by + 1) * side)};
    }
    // The range grown by k cells on every side, inside the grid.
    CellRange grown(const CellRange& r, std::uint32_t k) const {
        const Grid& g = occupancy.grid;
        return {r.x0 > k ? r.x0 - k : 0, r.y0 > k ? r.y0 - k : 0, std::min(g.nx, r.x1 + k), std::min(g.ny, r.y1 + k)};
    }
    CellRange all() const { return {0, 0, occupancy.grid.nx, occupancy.grid.ny}; }
};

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
    b.nx = (g.nx + b.side - 1) / b.side, b.ny = (g.ny + b.side - 1) / b.side;
    b.halo = std::max<std::uint32_t>(2, b.side / 32);
    return b;
}

// Hull candidates: the points not strictly inside the filter polygon (the
// octagon of extremes, then the hull of the candidates kept so far), with
// their ids; reduced to the points on their own hull when they grow large.
class HullCandidates {
public:
    explicit HullCandidates(std::vector<Point> octagon) : filter_(std::move(octagon)), box_(inner_box(filter_)) {}

    // False when p is surely not a hull point (strictly inside the filter polygon).
    bool may_be_on_hull(const Point& p) const {
        return filter_.empty() || (!box_.contains(p) && !strictly_inside_fan(filter_, p));
    }

    // Keeps a point that may be on the hull.
    void add(const Point& p, PointId id) { xy_.push_back(p), id_.push_back(id); }

    // Reduces the candidates when they have grown large; call between chunks
    // (the filter polygon changes).
    void settle() {
        if (xy_.size() >= cap_) reduce();
    }

    // The global hull. Throws NotTileable (collinear input).
    GlobalHull hull() {
        distinct();
        GlobalHull hull;
        hull.edges = hull_edges_of(xy_);
        std::vector<char> on_hull(xy_.size(), 0);
        for (Edge& e : hull.edges) on_hull[e.a] = on_hull[e.b] = 1, e = make_edge(id_[e.a], id_[e.b]);
        std::sort(hull.edges.begin(), hull.edges.end());
        for (std::size_t k = 0; k < xy_.size(); ++k)
            if (on_hull[k]) hull.vertices.push_back(xy_[k]);
        return hull;
    }

private:
    // Drops repeated coordinates, keeping the smallest id of each.
    void distinct() {
        std::vector<std::uint32_t> order(xy_.size());
        for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) {
            if (xy_[l].x != xy_[r].x) return xy_[l].x < xy_[r].x;
            if (xy_[l].y != xy_[r].y) return xy_[l].y < xy_[r].y;
            return id_[l] < id_[r];
        });
        std::vector<Point> xy;
        std::vector<PointId> id;
        for (std::uint32_t k : order)
            if (xy.empty() || !(xy.back() == xy_[k])) xy.push_back(xy_[k]), id.push_back(id_[k]);
        xy_.swap(xy), id_.swap(id);
    }

    // Keeps only the candidates on their own hull (the others are inside the global hull).
    void reduce() {
        distinct();
        try {
            std::vector<char> on_hull(xy_.size(), 0);
            for (const Edge& e : hull_edges_of(xy_)) on_hull[e.a] = on_hull[e.b] = 1;
            std::size_t out = 0;
            for (std::size_t k = 0; k < xy_.size(); ++k)
                if (on_hull[k]) xy_[out] = xy_[k], id_[out] = id_[k], ++out;
            xy_.resize(out), id_.resize(out);
            if (std::vector<Point> ring = convex_ring(xy_); !ring.empty()) filter_ = std::move(ring), box_ = inner_box(filter_);
        } catch (const NotTileable&) {
            // collinear so far: nothing to drop yet
        }
        cap_ = std::max(cap_, 2 * xy_.size());
    }

    std::vector<Point> filter_;
    InnerBox box_;  // inside filter_: most points need no fan test
    std::vector<Point> xy_;
    std::vector<PointId> id_;
    std::size_t cap_ = kCandidatesFirstCap;
};

// Spills every point into its block's list and the halo lists of the blocks
// within the halo distance; marks the occupied cells and keeps hull candidates.
void second_pass(const PointScan& scan, std::size_t points, Blocks& blocks, PageStore& store,
                 HullCandidates& candidates) {
    const auto changed = [] { return std::runtime_error("the input changed between the streaming path's two passes"); };
    const Grid& g = blocks.occupancy.grid;
    const std::size_t n_blocks = blocks.count();
    std::vector<std::uint32_t> column, row;
    std::vector<char> candidate;
    PointId next_id = 0;
    scan([&](std::span<const Point> chunk) {
        if (chunk.size() > points - next_id) throw changed();
        column.resize(chunk.size()), row.resize(chunk.size()), candidate.resize(chunk.size());
        tbb::parallel_for(std::size_t{0}, chunk.size(), [&](std::size_t i) {
            column[i] = g.column(chunk[i].x), row[i] = g.row(chunk[i].y);
            candidate[i] = candidates.may_be_on_hull(chunk[i]);
        });
        for (std::size_t i = 0; i < chunk.size(); ++i, ++next_id) {
            const std::uint32_t x = column[i], y = row[i], h = blocks.halo;
            blocks.occupancy.mark(blocks.occupancy.cell(x, y));
            const SpilledPoint p{chunk[i], next_id};
            const std::size_t own = blocks.block_of(x, y);
            store.add(own, p);
            const std::uint32_t bx0 = (x > h ? x - h : 0) / blocks.side, bx1 = std::min(blocks.nx - 1, (x + h) / blocks.side);
            const std::uint32_t by0 = (y > h ? y - h : 0) / blocks.side, by1 = std::min(blocks.ny - 1, (y + h) / blocks.side);
            for (std::uint32_t by = by0; by <= by1; ++by)
                for (std::uint32_t bx = bx0; bx <= bx1; ++bx)
                    if (std::size_t b = std::size_t{by} * blocks.nx + bx; b != own) store.add(n_blocks + b, p);
            if (candidate[i]) candidates.add(chunk[i], next_id);
        }
        candidates.settle();
    });
    if (next_id != points) throw changed();
    store.flush();
}

// Appends the elements of from to to.
template <class T>
void append(std::vector<T>& to, const std::vector<T>& from) {
    to.insert(to.end(), from.begin(), from.end());
}

// A run of pages of one block list, read by one task.
struct PagePiece {
    std::size_t list, first, last;
};

// The given lists cut into pieces of a few pages, in list and page order.
std::vector<PagePiece> page_pieces(const PageStore& store, std::span<const std::size_t> lists) {
    constexpr std::size_t kPagesAPiece = 16;
    std::vector<PagePiece> pieces;
    for (std::size_t list : lists)
        for (std::size_t page = 0; page < store.pages(list); page += kPagesAPiece)
            pieces.push_back({list, page, std::min(store.pages(list), page + kPagesAPiece)});
    return pieces;
}

// The points of block lists `lists` that keep() accepts by their cell, in
// list and page order, own marking those of block b's own list: the pieces
// are read and filtered in parallel, then joined in order.
template <class Keep>
Window read_lists(const Blocks& blocks, const PageStore& store, std::span<const std::size_t> lists, std::size_t b,
                  Keep keep) {
    const std::vector<PagePiece> pieces = page_pieces(store, lists);
    std::vector<Window> parts(pieces.size());
    const Grid& g = blocks.occupancy.grid;
    tbb::parallel_for(std::size_t{0}, pieces.size(), [&](std::size_t i) {
        const PagePiece& piece = pieces[i];
        Window& part = parts[i];
        store.read(piece.list, piece.first, piece.last, [&](std::span<const SpilledPoint> page) {
            for (const SpilledPoint& p : page)
                if (keep(g.column(p.xy.x), g.row(p.xy.y)))
                    part.xy.push_back(p.xy), part.id.push_back(p.id), part.own.push_back(piece.list == b);
        });
    });
    Window w;
    for (const Window& part : parts) append(w.xy, part.xy), append(w.id, part.id), append(w.own, part.own);
    w.check.assign(w.xy.size(), 0);
    return w;
}

// The points of block b and its halo: the first window. Every point of the
// two lists goes in, so each piece is read in parallel straight to its place.
// No later window reads the halo list (they read block lists), so its pages are given back.
Window first_window(const Blocks& blocks, PageStore& store, std::size_t b) {
    const std::size_t lists[2] = {b, blocks.count() + b};
    const std::vector<PagePiece> pieces = page_pieces(store, lists);
    std::vector<std::size_t> at(pieces.size() + 1, 0);
    for (std::size_t i = 0; i < pieces.size(); ++i)
        at[i + 1] = at[i] + store.count(pieces[i].list, pieces[i].first, pieces[i].last);
    Window w;
    w.xy.resize(at.back()), w.id.resize(at.back()), w.own.resize(at.back());
    tbb::parallel_for(std::size_t{0}, pieces.size(), [&](std::size_t i) {
        std::size_t k = at[i];
        store.read(pieces[i].list, pieces[i].first, pieces[i].last, [&](std::span<const SpilledPoint> page) {
            for (const SpilledPoint& p : page) w.xy[k] = p.xy, w.id[k] = p.id, w.own[k] = pieces[i].list == b, ++k;
        });
    });
    store.discard(lists[1]);
    w.check = w.own;
    w.loaded.base = blocks.grown(blocks.cells(b), blocks.halo);
    return w;
}

// The blocks holding the given cells, ascending.
std::vector<std::size_t> blocks_of_cells(const Blocks& blocks, std::span<const std::size_t> cells) {
    std::vector<std::size_t> out;
    const std::uint32_t nx = blocks.occupancy.grid.nx;
    for (std::size_t c : cells) out.push_back(blocks.block_of(std::uint32_t(c % nx), std::uint32_t(c / nx)));
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

// Every point in the loaded cells, read from the blocks holding them (none checked yet).
Window window_over(const Blocks& blocks, const PageStore& store, std::size_t b, LoadedCells loaded) {
    std::erase_if(loaded.extra, [&](std::size_t c) {
        return loaded.base.contains(std::uint32_t(c % blocks.occupancy.grid.nx), std::uint32_t(c / blocks.occupancy.grid.nx));
    });
    loaded.index(blocks.occupancy);
    std::vector<std::size_t> lists;
    const CellRange& r = loaded.base;
    if (!r.empty())
        for (std::uint32_t by = r.y0 / blocks.side; by <= (r.y1 - 1) / blocks.side; ++by)
            for (std::uint32_t bx = r.x0 / blocks.side; bx <= (r.x1 - 1) / blocks.side; ++bx)
                lists.push_back(std::size_t{by} * blocks.nx + bx);
    for (std::size_t list : blocks_of_cells(blocks, loaded.extra)) lists.push_back(list);
    std::sort(lists.begin(), lists.end());
    lists.erase(std::unique(lists.begin(), lists.end()), lists.end());
    Window w = read_lists(blocks, store, lists, b,
                          [&](std::uint32_t x, std::uint32_t y) { return loaded.contains(blocks.occupancy, x, y); });
    w.loaded = std::move(loaded);
    return w;
}

// Runs of final edges, one per block, in one spill file, each grouped into
// slices by the smaller id: slice j of every run holds the edges whose
// smaller id is in the j-th of equal id ranges. The merge sorts each slice
// whole, so a run is only grouped, not sorted.
class EdgeRuns {
public:
    // Runs of edges between ids below points.
    EdgeRuns(const std::string& folder, std::size_t points)
        : file_(folder), points_(points), slices_(std::max<std::size_t>(1, (points + kSliceIds - 1) / kSliceIds)) {}

    // Appends edges (in any order) as a run, grouped by slice (a counting sort, stable).
    void add(const std::vector<Edge>& edges) {
        if (edges.empty()) return;
        Run run{0, std::vector<std::size_t>(slices_ + 1, 0)};
        std::vector<std::uint32_t> slice(edges.size());
        for (std::size_t i = 0; i < edges.size(); ++i) ++run.cuts[(slice[i] = slice_of(edges[i].a)) + 1];
        std::partial_sum(run.cuts.begin(), run.cuts.end(), run.cuts.begin());
        std::vector<std::size_t> next(run.cuts.begin(), run.cuts.end() - 1);
        std::vector<Edge> grouped(edges.size());
        for (std::size_t i = 0; i < edges.size(); ++i) grouped[next[slice[i]]++] = edges[i];
        run.offset = file_.append(grouped.data(), grouped.size() * sizeof(Edge));
        runs_.push_back(std::move(run));
        total_ += edges.size();
    }

    // Hands every edge to sink in ascending order, a slice at a time: the
    // slices of all runs are read in order, sorted in parallel (a counting
    // sort on the slice's ids, far cheaper than a k-way merge of the runs),
    // and handed on in order.
    void merge(const EdgeSink& sink) const {
        std::size_t next = 0;
        tbb::parallel_pipeline(
            4,
            tbb::make_filter<void, std::pair<std::size_t, std::vector<Edge>>>(
                tbb::filter_mode::serial_in_order,
                [&](tbb::flow_control& control) {
                    if (next == slices_) {
                        control.stop();
                        return std::pair<std::size_t, std::vector<Edge>>{};
                    }
                    const std::size_t j = next++;
                    return std::pair{j, slice(j)};
                }) &
                tbb::make_filter<std::pair<std::size_t, std::vector<Edge>>, std::vector<Edge>>(
                    tbb::filter_mode::parallel,
                    [&](std::pair<std::size_t, std::vector<Edge>> edges) {
                        sort_edges_by_smaller(edges.second, first_id(edges.first), first_id(edges.first + 1));
                        return std::move(edges.second);
                    }) &
                tbb::make_filter<std::vector<Edge>, void>(tbb::filter_mode::serial_in_order, [&](const std::vector<Edge>& edges) {
                    if (!edges.empty()) sink(edges);
                }));
    }

    std::size_t total() const { return total_; }
    std::uint64_t bytes() const { return file_.size(); }

private:
    static constexpr std::size_t kSliceIds = std::size_t{1} << 20;  // ids per slice: about as many edges

    struct Run {
        std::uint64_t offset;
        std::vector<std::size_t> cuts;  // slice j is [cuts[j], cuts[j + 1])
    };

    // The smallest id of slice j (points_ for j == slices_).
    PointId first_id(std::size_t j) const { return static_cast<PointId>(std::uint64_t(points_) * j / slices_); }

    // The slice holding id a: the last j with first_id(j) <= a (the estimate is off by at most one).
    std::uint32_t slice_of(PointId a) const {
        auto j = static_cast<std::size_t>(std::uint64_t(a) * slices_ / std::max<std::size_t>(1, points_));
        j = std::min(j, slices_ - 1);
        while (j + 1 < slices_ && first_id(j + 1) <= a) ++j;
        while (j > 0 && first_id(j) > a) --j;
        return static_cast<std::uint32_t>(j);
    }

    // Slice j of every run, unsorted.
    std::vector<Edge> slice(std::size_t j) const {
        std::size_t count = 0;
        for (const Run& r : runs_) count += r.cuts[j + 1] - r.cuts[j];
        std::vector<Edge> edges(count);
        Edge* at = edges.data();
        for (const Run& r : runs_) {
            const std::size_t n = r.cuts[j + 1] - r.cuts[j];
            if (n) file_.read(r.offset + r.cuts[j] * sizeof(Edge), at, n * sizeof(Edge));
            at += n;
        }
        return edges;
    }

    SpillFile file_;
    std::size_t points_;
    std::size_t slices_;
    std::vector<Run> runs_;
    std::size_t total_ = 0;
};

// Two-shortest choices across blocks, waiting for the other block.
class CrossChoices {
public:
    explicit CrossChoices(std::size_t blocks) : toward_(blocks), done_(blocks, 0) {}

    // Settles block b's choices towards other blocks: a choice that a processed
    // block returned is a final edge (appended to edges); the others wait for
    // their block. With curves, also the final edges' coordinates and the waiting choices.
    void settle(std::size_t b, const std::vector<CrossChoice>& choices, const Blocks& blocks, std::vector<Edge>& edges,
                BlockCurveInput* curves) {
        std::vector<Edge>& waiting = toward_[b];
        std::sort(waiting.begin(), waiting.end());
        const Grid& g = blocks.occupancy.grid;
        for (const CrossChoice& c : choices) {
            const std::size_t other = blocks.block_of(g.column(c.to_xy.x), g.row(c.to_xy.y));
            const Edge e = make_edge(c.from, c.to);
            if (!done_[other]) {
                toward_[other].push_back(e);
                if (curves) curves->waiting.emplace_back(c.from, static_cast<std::uint32_t>(other));
            } else if (std::binary_search(waiting.begin(), waiting.end(), e)) {
                edges.push_back(e);
                if (curves) {
                    curves->edge_xy.push_back(e.a == c.from ? c.from_xy : c.to_xy);
                    curves->edge_xy.push_back(e.a == c.from ? c.to_xy : c.from_xy);
                }
            }
        }
        std::vector<Edge>().swap(waiting);
        done_[b] = 1;
    }

private:
    std::vector<std::vector<Edge>> toward_;  // per block: choices made towards its vertices
    std::vector<char> done_;
};

// One block's final inside edges, its deferred and cross-block choices.
struct BlockChoices {
    std::vector<Edge> edges, deferred;
    std::vector<Point> edge_xy, deferred_xy;  // with coordinates: two an edge
    std::vector<PointId> duplicates_of_block;
    std::vector<CrossChoice> cross;
    std::size_t vertices = 0, duplicates = 0;
};


// Marks for checking the window's block points among the failed ids.
void check_failed(Window& w, const std::vector<PointId>& failed) {
    for (std::size_t k = 0; k < w.xy.size(); ++k)
        w.check[k] = w.own[k] && std::binary_search(failed.begin(), failed.end(), w.id[k]);
}

// The tile size for a window: few checked points (a regrown window) get
// one-cell tiles, so only the cells around them are triangulated.
double tile_points_for(const Window& w, const StreamOptions& options) {
    const auto checked = static_cast<std::size_t>(std::count(w.check.begin(), w.check.end(), std::uint8_t{1}));
    return checked * 8 < w.xy.size() ? kPointsPerCell : double(options.tile_points);
}

// The cells of the window after one whose stars failed: after the first
// window only the cells the failed stars reach and need (a small window);
// after a later one those added to its cells, so the windows grow and the
// loop ends.
LoadedCells next_cells(const LoadedCells& loaded, const WindowOutcome& out, bool after_block_window) {
    LoadedCells next;
    if (!after_block_window) next = loaded;
    std::vector<std::size_t> cells, all;
    std::set_union(out.reach.begin(), out.reach.end(), out.needed.begin(), out.needed.end(), std::back_inserter(cells));
    std::set_union(next.extra.begin(), next.extra.end(), cells.begin(), cells.end(), std::back_inserter(all));
    next.extra.swap(all);
    return next;
}

// Peels block b from its first window, growing the window until every owned star is decided: a
// small window around the stars that reach past the first one, grown by the
// cells they still need, or a wider rectangle when a window is degenerate.
// Later windows decide only the stars earlier ones could not.
BlockChoices peel_block(const Blocks& blocks, const PageStore& store, const GlobalHull& hull, std::size_t b, Window w,
                        const StreamOptions& options, bool with_xy, StreamStats& stats) {
    BlockChoices block;
    std::uint32_t margin = blocks.halo;
    bool spans_block = true;  // the window holds the whole block and its halo
    for (;;) {
        ++stats.windows;
        stats.window_points += w.xy.size();
        stats.largest_window = std::max(stats.largest_window, w.xy.size());
        std::vector<PointId> pending;
        try {
            WindowOutcome out = peel_window(w, blocks.occupancy, hull, tile_points_for(w, options), with_xy);
            if (block.edges.empty()) block.edges = std::move(out.edges), block.edge_xy = std::move(out.edge_xy);
            else append(block.edges, out.edges), append(block.edge_xy, out.edge_xy);
            append(block.deferred, out.deferred), append(block.cross, out.cross);
            append(block.deferred_xy, out.deferred_xy), append(block.duplicates_of_block, out.duplicates_of_block);
            block.vertices += out.decided, block.duplicates += out.duplicates;
            if (out.failed.empty()) return block;
            w = window_over(blocks, store, b, next_cells(w.loaded, out, spans_block));
            spans_block = false;
            pending = std::move(out.failed);
        } catch (const NotTileable&) {
            if (w.loaded.base == blocks.all()) throw;
            if (spans_block) margin *= 2;  // a small window goes back to the block's rectangle, with its cells
            LoadedCells wider = w.loaded;
            wider.base = blocks.grown(blocks.cells(b), margin);
            for (std::size_t k = 0; k < w.xy.size(); ++k)
                if (w.check[k]) pending.push_back(w.id[k]);
            std::sort(pending.begin(), pending.end());
            w = window_over(blocks, store, b, std::move(wider));
            spans_block = true;
        }
        check_failed(w, pending);
        ++stats.regrown;
    }
}

// The deferred choices made at both ends (each appears twice), appended to
// the block's edges, with their coordinates when it has them.
void add_mutual_deferred(BlockChoices& block) {
    std::vector<std::uint32_t> order(block.deferred.size());
    std::iota(order.begin(), order.end(), std::uint32_t{0});
    std::sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) { return block.deferred[l] < block.deferred[r]; });
    const bool with_xy = !block.deferred_xy.empty();
    for (std::size_t k = 1; k < order.size(); ++k) {
        if (!(block.deferred[order[k]] == block.deferred[order[k - 1]])) continue;
        block.edges.push_back(block.deferred[order[k]]);
        if (with_xy) block.edge_xy.push_back(block.deferred_xy[2 * order[k]]), block.edge_xy.push_back(block.deferred_xy[2 * order[k] + 1]);
    }
}

// The block's own points (ascending id: the list is in input order), for the curves.
std::vector<SpilledPoint> owned_points(const Window& w) {
    std::vector<SpilledPoint> owned;
    for (std::size_t k = 0; k < w.xy.size(); ++k)
        if (w.own[k]) owned.push_back(SpilledPoint{w.xy[k], w.id[k]});
    const auto by_id = [](const SpilledPoint& l, const SpilledPoint& r) { return l.id < r.id; };
    if (!std::is_sorted(owned.begin(), owned.end(), by_id)) std::sort(owned.begin(), owned.end(), by_id);
    return owned;
}

// Where a streaming run's results go: edges in order, or curves.
struct Sinks {
    const EdgeSink* edges = nullptr;
    const CurvesSink* curves = nullptr;
};

// The folder for spill files.
std::string spill_folder(const StreamOptions& options) {
    if (!options.tmp_dir.empty()) return options.tmp_dir;
    const char* tmp = std::getenv("TMPDIR");
    return tmp && *tmp ? tmp : "/tmp";
}

// Nests the store's curves, counts them into stats and hands the store to sink.
void hand_on_curves(CurveStore& store, const CurvesSink& sink, StreamStats& stats, StageClock* laps = nullptr) {
    store.nest();
    if (laps) laps->lap("nesting");
    stats.closed_curves = store.closed(), stats.open_curves = store.size() - store.closed();
    stats.holes = store.holes(), stats.isolated_points = store.isolated();
    sink(store);
}

// Reads every point and runs the in-memory path: for degenerate input (collinear, overflowing).
void run_in_memory(const PointScan& scan, const StreamOptions& options, const Sinks& sinks, StreamStats& stats) {
    std::vector<Point> points;
    scan([&](std::span<const Point> chunk) { points.insert(points.end(), chunk.begin(), chunk.end()); });
    Options in_memory;
    in_memory.threads = options.threads;
    in_memory.tile_points = options.tile_points;
    const Reconstruction r = reconstruct(points, in_memory);
    stats.fell_back = true;
    stats.vertices = r.stats.vertices, stats.duplicates = r.stats.duplicates, stats.output_edges = r.edges.size();
    if (sinks.edges) (*sinks.edges)(r.edges);
    if (!sinks.curves) return;
    CurveStore store(spill_folder(options), {}, points.size());
    std::vector<PointId> ids;
    std::vector<Point> xy;
    for (std::size_t c = 0; c < r.curves.size(); ++c) {
        const auto vertices = r.curves.vertices(c);
        ids.assign(vertices.begin(), vertices.end());
        xy.clear();
        for (PointId id : ids) xy.push_back(points[id]);
        store.add_curve(r.curves.info[c].kind, ids, xy);
    }
    for (PointId id : r.isolated) store.add_isolated(id, points[id]);
    hand_on_curves(store, *sinks.curves, stats);
}

// Reports progress when asked.
void report(const StreamOptions& options, double done) {
    if (options.progress) options.progress(done);
}

// The first block from b on that holds points (blocks.count() when none does).
std::size_t next_block(const Blocks& blocks, const PageStore& store, std::size_t b) {
    while (b < blocks.count() && store.count(b) == 0) ++b;
    return b;
}

// Peels every block in row order into runs, or into curves. While a block is
// peeled, the next block's first window is read and the previous block's
// edges are grouped and written (or joined into curves), beside it: the tiles
// leave gaps that these serial steps fill.
void peel_blocks(const Blocks& blocks, PageStore& store, const GlobalHull& hull, const StreamOptions& options,
                 EdgeRuns* runs, CurveFeed* curves, StreamStats& stats) {
    CrossChoices cross(blocks.count());
    std::uint64_t done = 0;
    Window next_window;
    std::vector<Edge> finished;  // the previous block's edges, being sorted and written
    BlockCurveInput finished_curves;
    tbb::task_group loading, finishing;  // declared after what they use: on unwinding they wait first
    std::size_t b = next_block(blocks, store, 0);
    if (b < blocks.count()) next_window = first_window(blocks, store, b);
    while (b < blocks.count()) {
        ++stats.blocks;
        Window w = std::move(next_window);
        const std::size_t after = next_block(blocks, store, b + 1);
        if (after < blocks.count()) loading.run([&, after] { next_window = first_window(blocks, store, after); });
        BlockCurveInput input;
        if (curves) input.block = b, input.owned = owned_points(w);
        BlockChoices block = peel_block(blocks, store, hull, b, std::move(w), options, curves != nullptr, stats);
        add_mutual_deferred(block);
        if (curves) input.edge_xy = std::move(block.edge_xy);
        cross.settle(b, block.cross, blocks, block.edges, curves ? &input : nullptr);
        stats.vertices += block.vertices, stats.duplicates += block.duplicates;
        finishing.wait();
        finished = std::move(block.edges);
        if (curves) {
            std::sort(block.duplicates_of_block.begin(), block.duplicates_of_block.end());
            input.duplicates = std::move(block.duplicates_of_block);
            finished_curves = std::move(input);
        }
        finishing.run([&] {
            if (runs) runs->add(finished);
            if (curves) {
                stats.output_edges += finished.size();
                finished_curves.edges = std::move(finished);
                curves->add(finished_curves);
                finished_curves = BlockCurveInput{};
            }
        });
        done += store.count(b);
        report(options, 0.25 + (curves ? 0.5 : 0.65) * double(done) / double(stats.points));
        loading.wait();
        b = after;
    }
    finishing.wait();
}

// Cuts of the x axis into nesting bands of about band_points points: each
// block column is cut evenly by the points its blocks hold.
std::vector<double> band_cuts(const Blocks& blocks, const PageStore& store, std::size_t band_points) {
    const Grid& g = blocks.occupancy.grid;
    std::vector<double> cuts;
    for (std::uint32_t bx = 0; bx < blocks.nx; ++bx) {
        std::uint64_t points = 0;
        for (std::uint32_t by = 0; by < blocks.ny; ++by) points += store.count(std::size_t{by} * blocks.nx + bx);
        const double x0 = g.min_x + double(bx * blocks.side) * g.cell_w;
        const double width = double(blocks.side) * g.cell_w;
        const std::uint64_t parts = std::max<std::uint64_t>(1, (points + band_points - 1) / band_points);
        if (bx > 0) cuts.push_back(x0);
        for (std::uint64_t k = 1; k < parts; ++k) cuts.push_back(x0 + width * double(k) / double(parts));
    }
    std::sort(cuts.begin(), cuts.end());
    return cuts;
}

// The whole streaming run, inside the caller's arena.
StreamStats run(const PointScan& scan, const StreamOptions& options, const Sinks& sinks) {
    StreamStats stats;
    StageClock laps(stats.stages);
    const FirstPass pass = first_pass(scan);
    if (pass.points >= std::size_t{0xffffffffu}) throw std::invalid_argument("too many points for 32-bit ids");
    stats.points = pass.points;
    laps.lap("bounds");
    report(options, 0.1);
    std::optional<Blocks> blocks;
    try {
        if (pass.points >= 3) blocks = make_blocks(pass, block_points_of(options, sinks.curves != nullptr));
    } catch (const NotTileable&) {
    }
    if (!blocks) return run_in_memory(scan, options, sinks, stats), stats;
    const std::string folder = spill_folder(options);
    std::optional<PageStore> store(std::in_place, folder, 2 * blocks->count(), kPageBufferBytes);
    HullCandidates candidates(pass.octagon);
    second_pass(scan, pass.points, *blocks, *store, candidates);
    stats.spill_bytes = store->bytes();
    laps.lap("spill");
    report(options, 0.25);
    GlobalHull hull;
    try {
        hull = candidates.hull();
    } catch (const NotTileable&) {
        return run_in_memory(scan, options, sinks, stats), stats;
    }
    stats.hull_vertices = hull.vertices.size();
    laps.lap("hull");
    std::optional<EdgeRuns> runs;
    std::optional<CurveStore> curves;
    std::optional<CurveFeed> feed;
    if (sinks.edges) runs.emplace(folder, pass.points);
    if (sinks.curves) {
        const std::size_t band_points = options.memory_mb * (std::size_t{1} << 20) / 4 / kBytesPerNestRecord;
        curves.emplace(folder, band_cuts(*blocks, *store, std::max<std::size_t>(band_points, 1024)), pass.points);
        feed.emplace(pass.points, blocks->count(), *curves);
    }
    try {
        peel_blocks(*blocks, *store, hull, options, runs ? &*runs : nullptr, feed ? &*feed : nullptr, stats);
    } catch (const NotTileable&) {
        stats = StreamStats{};
        stats.points = pass.points;
        feed.reset(), curves.reset();
        return run_in_memory(scan, options, sinks, stats), stats;
    }
    store.reset();  // its page-cache pages serve the output's writes
    laps.lap("blocks");
    if (runs) {
        stats.spill_bytes += runs->bytes();
        runs->merge(*sinks.edges);
        stats.output_edges = runs->total();
        laps.lap("merge");
    }
    if (curves) {
        feed->finish();
        feed.reset();
        laps.lap("curves");
        curves->on_progress([&](double done) { report(options, 0.8 + 0.2 * done); });
        hand_on_curves(*curves, *sinks.curves, stats, &laps);
        stats.spill_bytes += curves->bytes();
        laps.lap("write");
    }
    report(options, 1.0);
    return stats;
}

}  // namespace
}  // namespace stream

StreamStats reconstruct_streaming(const PointScan& scan, const StreamOptions& options, const EdgeSink& sink) {
    return run_in_arena(options.threads, [&] { return stream::run(scan, options, {&sink, nullptr}); });
}

StreamStats reconstruct_streaming_curves(const PointScan& scan, const StreamOptions& options, const CurvesSink& sink) {
    return run_in_arena(options.threads, [&] { return stream::run(scan, options, {nullptr, &sink}); });
}

}  // namespace peel
