// Peeling one block of the streaming path, window by window.
#include "engine/stream/block_peel.hpp"

#include <algorithm>
#include <iterator>
#include <numeric>

#include <tbb/parallel_for.h>

#include "engine/tile/grid.hpp"
#include "engine/triangulate/certified_tile.hpp"

namespace peel::detail::stream {
namespace {

constexpr std::size_t kPagesAPiece = 16;

// Appends the elements of from to to.
template <class T>
void append(std::vector<T>& to, const std::vector<T>& from) {
    to.insert(to.end(), from.begin(), from.end());
}

// A run of pages of one part of a block list, read by one task.
struct PagePiece {
    ListPart part;
    std::size_t list, first, last;
};

// The given lists cut into pieces of a few pages, in list, part and page order.
std::vector<PagePiece> page_pieces(const BlockLists& lists, std::span<const std::size_t> wanted) {
    std::vector<PagePiece> pieces;
    for (std::size_t list : wanted)
        for (const ListPart& part : lists.parts(list))
            for (std::size_t page = 0; page < part.store->pages(part.list); page += kPagesAPiece)
                pieces.push_back({part, list, page, std::min(part.store->pages(part.list), page + kPagesAPiece)});
    return pieces;
}

// Appends a window's points to another's.
void append_window(Window& to, const Window& from) {
    append(to.xy, from.xy);
    append(to.id, from.id);
    append(to.own, from.own);
}

// The points of block lists `wanted` that keep() accepts by their cell, in
// list and page order, own marking those of block b's own list: the pieces
// are read and filtered in parallel, then joined in order.
template <class Keep>
Window read_lists(const Blocks& blocks, const BlockLists& lists, std::span<const std::size_t> wanted, std::size_t b,
                  Keep keep) {
    const std::vector<PagePiece> pieces = page_pieces(lists, wanted);
    std::vector<Window> parts(pieces.size());
    const Grid& g = blocks.occupancy.grid;
    tbb::parallel_for(std::size_t{0}, pieces.size(), [&](std::size_t i) {
        const PagePiece& piece = pieces[i];
        Window& part = parts[i];
        piece.part.store->read(piece.part.list, piece.first, piece.last, [&](std::span<const SpilledPoint> page) {
            for (const SpilledPoint& p : page) {
                if (!keep(g.column(p.xy.x), g.row(p.xy.y))) continue;
                part.xy.push_back(p.xy);
                part.id.push_back(p.id);
                part.own.push_back(piece.list == b);
            }
        });
    });
    Window w;
    for (const Window& part : parts) append_window(w, part);
    w.check.assign(w.xy.size(), 0);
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

// Drops the extra cells inside the base rectangle.
void drop_extra_in_base(const Blocks& blocks, LoadedCells& loaded) {
    const std::uint32_t nx = blocks.occupancy.grid.nx;
    std::erase_if(loaded.extra, [&](std::size_t c) { return loaded.base.contains(std::uint32_t(c % nx), std::uint32_t(c / nx)); });
}

// Every point in the loaded cells, read from the blocks holding them (none checked yet).
Window window_over(const Blocks& blocks, const BlockLists& lists, std::size_t b, LoadedCells loaded) {
    drop_extra_in_base(blocks, loaded);
    loaded.index(blocks.occupancy);
    const std::vector<std::size_t> wanted = window_lists(blocks, loaded);
    Window w = read_lists(blocks, lists, wanted, b,
                          [&](std::uint32_t x, std::uint32_t y) { return loaded.contains(blocks.occupancy, x, y); });
    w.loaded = std::move(loaded);
    return w;
}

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

// Adds a window's outcome to the block's choices.
void add_outcome(BlockChoices& block, WindowOutcome& out) {
    if (block.edges.empty()) {
        block.edges = std::move(out.edges);
        block.edge_xy = std::move(out.edge_xy);
    } else {
        append(block.edges, out.edges);
        append(block.edge_xy, out.edge_xy);
    }
    append(block.deferred, out.deferred);
    append(block.cross, out.cross);
    append(block.deferred_xy, out.deferred_xy);
    append(block.duplicates_of_block, out.duplicates_of_block);
    block.vertices += out.decided;
    block.duplicates += out.duplicates;
}

// Peels the loaded window: sets what to load next, or marks the block done.
void peel_loaded_window(BlockPeel& s, const PeelContext& c, StreamStats& stats) {
    const Window& w = s.window;
    ++stats.windows;
    stats.window_points += w.xy.size();
    stats.largest_window = std::max(stats.largest_window, w.xy.size());
    try {
        WindowOutcome out = peel_window(w, c.blocks.occupancy, c.hull, tile_points_for(w, c.options), c.with_xy);
        add_outcome(s.choices, out);
        if (out.failed.empty()) {
            s.done = true;
            return;
        }
        s.to_load = next_cells(w.loaded, out, s.spans_block);
        s.spans_block = false;
        s.pending = std::move(out.failed);
    } catch (const NotTileable&) {
        if (w.loaded.base == c.blocks.all()) throw;
        if (s.spans_block) s.margin *= 2;  // a small window goes back to the block's rectangle, with its cells
        LoadedCells wider = w.loaded;
        wider.base = c.blocks.grown(c.blocks.cells(s.block), s.margin);
        s.pending.clear();
        for (std::size_t k = 0; k < w.xy.size(); ++k)
            if (w.check[k]) s.pending.push_back(w.id[k]);
        std::sort(s.pending.begin(), s.pending.end());
        s.to_load = std::move(wider);
        s.spans_block = true;
    }
}

}  // namespace

// The lists of one page store.
BlockLists BlockLists::of(PageStore& store) {
    return {[&store](std::size_t list) { return std::vector<ListPart>{{&store, list}}; }};
}

// The points of block b and its halo: the first window. Every point of the
// two lists goes in, so each piece is read in parallel straight to its place.
// No later window reads the halo list (they read block lists), so its pages are given back.
Window first_window(const Blocks& blocks, const BlockLists& lists, std::size_t b) {
    const std::size_t wanted[2] = {b, blocks.count() + b};
    const std::vector<PagePiece> pieces = page_pieces(lists, wanted);
    std::vector<std::size_t> at(pieces.size() + 1, 0);
    for (std::size_t i = 0; i < pieces.size(); ++i)
        at[i + 1] = at[i] + pieces[i].part.store->count(pieces[i].part.list, pieces[i].first, pieces[i].last);
    Window w;
    w.xy.resize(at.back());
    w.id.resize(at.back());
    w.own.resize(at.back());
    tbb::parallel_for(std::size_t{0}, pieces.size(), [&](std::size_t i) {
        std::size_t k = at[i];
        const PagePiece& piece = pieces[i];
        piece.part.store->read(piece.part.list, piece.first, piece.last, [&](std::span<const SpilledPoint> page) {
            for (const SpilledPoint& p : page) {
                w.xy[k] = p.xy;
                w.id[k] = p.id;
                w.own[k] = piece.list == b;
                ++k;
            }
        });
    });
    for (const ListPart& part : lists.parts(wanted[1])) part.store->discard(part.list);
    w.check = w.own;
    w.loaded.base = blocks.grown(blocks.cells(b), blocks.halo);
    return w;
}

// The block lists a window over these cells reads, ascending.
std::vector<std::size_t> window_lists(const Blocks& blocks, const LoadedCells& loaded) {
    std::vector<std::size_t> lists;
    const CellRange& r = loaded.base;
    if (!r.empty())
        for (std::uint32_t by = r.y0 / blocks.side; by <= (r.y1 - 1) / blocks.side; ++by)
            for (std::uint32_t bx = r.x0 / blocks.side; bx <= (r.x1 - 1) / blocks.side; ++bx)
                lists.push_back(std::size_t{by} * blocks.nx + bx);
    for (std::size_t list : blocks_of_cells(blocks, loaded.extra)) lists.push_back(list);
    std::sort(lists.begin(), lists.end());
    lists.erase(std::unique(lists.begin(), lists.end()), lists.end());
    return lists;
}

// Starts peeling block b from its first window.
BlockPeel start_block_peel(const Blocks& blocks, std::size_t b, Window first) {
    BlockPeel s;
    s.block = b;
    s.margin = blocks.halo;
    s.window = std::move(first);
    return s;
}

// Peels windows of the block until it is decided, or its next window lacks points.
bool advance_block_peel(BlockPeel& s, const PeelContext& c, StreamStats& stats,
                        const std::function<bool(const LoadedCells& cells)>& ready) {
    while (!s.done) {
        if (!s.loaded) {
            if (ready && !ready(s.to_load)) return false;
            s.window = window_over(c.blocks, c.lists, s.block, std::move(s.to_load));
            s.to_load = LoadedCells{};
            check_failed(s.window, s.pending);
            ++stats.regrown;
            s.loaded = true;
        }
        peel_loaded_window(s, c, stats);
        if (s.done) break;
        s.loaded = false;
        s.window = Window{};
    }
    s.window = Window{};
    return true;
}

// Peels block b to the end from its first window, every list at hand.
BlockChoices peel_block(const PeelContext& context, std::size_t b, Window w, StreamStats& stats) {
    BlockPeel s = start_block_peel(context.blocks, b, std::move(w));
    advance_block_peel(s, context, stats, {});
    return std::move(s.choices);
}

// The deferred choices made at both ends, appended to the block's edges.
void add_mutual_deferred(BlockChoices& block) {
    std::vector<std::uint32_t> order(block.deferred.size());
    std::iota(order.begin(), order.end(), std::uint32_t{0});
    std::sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) { return block.deferred[l] < block.deferred[r]; });
    const bool with_xy = !block.deferred_xy.empty();
    for (std::size_t k = 1; k < order.size(); ++k) {
        if (!(block.deferred[order[k]] == block.deferred[order[k - 1]])) continue;
        block.edges.push_back(block.deferred[order[k]]);
        if (!with_xy) continue;
        block.edge_xy.push_back(block.deferred_xy[2 * order[k]]);
        block.edge_xy.push_back(block.deferred_xy[2 * order[k] + 1]);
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

}  // namespace peel::detail::stream
