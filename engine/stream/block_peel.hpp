// Peeling one block of the streaming path: its first window (the block and
// its halo), then windows regrown until every star the block owns is decided.
// The loop's state is a value (BlockPeel), so a caller whose block lists are
// not all at hand (a rank of peel-mpi) can stop where a window needs lists it
// lacks, fetch them, and go on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "engine/stream/blocks.hpp"
#include "engine/stream/spill.hpp"
#include "engine/stream/window.hpp"
#include "peel/stream.hpp"
#include "peel/types.hpp"

namespace peel::detail::stream {

// One page store's list: a part of a block list.
struct ListPart {
    PageStore* store = nullptr;
    std::size_t list = 0;
};

// Where the windows read block lists (list b: block b's own points; list
// blocks.count() + b: its halo): each list is the concatenation of parts, in
// ascending id order. The streaming path has one page store; a rank of peel-mpi
// one per sending rank, and stores for the lists it fetched.
struct BlockLists {
    std::function<std::vector<ListPart>(std::size_t list)> parts;

    // The lists of one page store.
    static BlockLists of(PageStore& store);
};

// One block's final inside edges, its deferred and cross-block choices.
struct BlockChoices {
    std::vector<Edge> edges, deferred;
    std::vector<Point> edge_xy, deferred_xy;  // with coordinates: two an edge
    std::vector<PointId> duplicates_of_block;
    std::vector<CrossChoice> cross;
    std::size_t vertices = 0, duplicates = 0;
};

// The points of block b and its halo: the first window. The halo list's pages are given back.
Window first_window(const Blocks& blocks, const BlockLists& lists, std::size_t b);

// Where peeling one block stands: the choices so far, and the window to peel
// next (loaded), or the cells it is to hold and the ids it checks (not loaded).
struct BlockPeel {
    std::size_t block = 0;
    BlockChoices choices;
    std::uint32_t margin = 0;
    bool spans_block = true;  // the window holds (or is to hold) the whole block and its halo
    bool loaded = true;
    Window window;
    LoadedCells to_load;
    std::vector<PointId> pending;
    bool done = false;
};

// Starts peeling block b from its first window.
BlockPeel start_block_peel(const Blocks& blocks, std::size_t b, Window first);

// The block lists a window over these cells reads, ascending.
std::vector<std::size_t> window_lists(const Blocks& blocks, const LoadedCells& loaded);

// What a window peel needs beside the block and its lists.
struct PeelContext {
    const Blocks& blocks;
    const BlockLists& lists;
    const GlobalHull& hull;
    const StreamOptions& options;
    bool with_xy = false;
};

// Peels windows of the block, growing the window until every owned star is
// decided (true; state.done): a small window around the stars that reach past
// the first one, grown by the cells they still need, or a wider rectangle when
// a window is degenerate. Later windows decide only the stars earlier ones
// could not. Returns false, leaving the state to resume from, when ready
// (if set) says the points of the next window's cells are not all at hand
// (state.to_load). Throws NotTileable when the whole grid is degenerate.
bool advance_block_peel(BlockPeel& state, const PeelContext& context, StreamStats& stats,
                        const std::function<bool(const LoadedCells& cells)>& ready);

// Calls visit(cell, block) for every occupied cell of the window's cells
// (its rectangle, then its extra cells outside it), with the block holding it.
template <class Visit>
void for_each_occupied_cell(const Blocks& blocks, const LoadedCells& cells, Visit visit) {
    const Occupancy& o = blocks.occupancy;
    for (std::uint32_t y = cells.base.y0; y < cells.base.y1; ++y)
        for (std::uint32_t x = cells.base.x0; x < cells.base.x1; ++x)
            if (o.occupied(o.cell(x, y))) visit(o.cell(x, y), blocks.block_of(x, y));
    for (std::size_t c : cells.extra) {
        const auto x = static_cast<std::uint32_t>(c % o.grid.nx), y = static_cast<std::uint32_t>(c / o.grid.nx);
        if (!cells.base.contains(x, y) && o.occupied(c)) visit(c, blocks.block_of(x, y));
    }
}

// Peels block b to the end from its first window, every list at hand.
BlockChoices peel_block(const PeelContext& context, std::size_t b, Window w, StreamStats& stats);

// The deferred choices made at both ends (each appears twice), appended to
// the block's edges, with their coordinates when it has them.
void add_mutual_deferred(BlockChoices& block);

// The block's own points (ascending id: the list is in input order), for the curves.
std::vector<SpilledPoint> owned_points(const Window& w);

}  // namespace peel::detail::stream
