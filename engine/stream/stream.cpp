// The streaming path: a first pass learns the bounds, a second bins the points
// into per-block page lists with halos; blocks are then peeled one window at a
// time in row order, and their final edges merged from sorted runs, or joined
// into curves as they come (curve_feed, curve_store).
#include "peel/stream.hpp"

#include <algorithm>
#include <cstdlib>
#include <optional>
#include <stdexcept>

#include <tbb/task_group.h>

#include "engine/pipeline/arena.hpp"
#include "engine/pipeline/stages.hpp"
#include "engine/stream/block_peel.hpp"
#include "engine/stream/blocks.hpp"
#include "engine/stream/hull_candidates.hpp"
#include "engine/stream/spill.hpp"
#include "engine/stream/stream_run.hpp"
#include "engine/tile/grid.hpp"

namespace peel {
namespace detail::stream {
namespace {

constexpr std::size_t kPageBufferBytes = std::size_t{64} << 20;  // all page buffers of the spill together

// Spills every point into its block's list and the halo lists of the blocks
// within the halo distance; marks the occupied cells and keeps hull candidates.
void second_pass(const PointScan& scan, std::size_t points, Blocks& blocks, PageStore& store,
                 HullCandidates& candidates) {
    const auto changed = [] { return std::runtime_error("the input changed between the streaming path's two passes"); };
    const Grid& g = blocks.occupancy.grid;
    const std::size_t n_blocks = blocks.count();
    ChunkCells cells;
    PointId next_id = 0;
    scan([&](std::span<const Point> chunk) {
        if (chunk.size() > points - next_id) throw changed();
        cells.locate(g, candidates, chunk);
        for (std::size_t i = 0; i < chunk.size(); ++i, ++next_id) {
            const std::uint32_t x = cells.column[i], y = cells.row[i];
            blocks.occupancy.mark(blocks.occupancy.cell(x, y));
            const SpilledPoint p{chunk[i], next_id};
            const std::size_t own = blocks.block_of(x, y);
            store.add(own, p);
            blocks.for_each_halo_block(x, y, own, [&](std::size_t b) { store.add(n_blocks + b, p); });
            if (cells.candidate[i]) candidates.add(chunk[i], next_id);
        }
        candidates.reduce_when_large();
    });
    if (next_id != points) throw changed();
    store.flush();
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
    const BlockLists lists = BlockLists::of(store);
    const PeelContext context{blocks, lists, hull, options, curves != nullptr};
    CrossChoices cross(blocks.count());
    std::uint64_t done = 0;
    Window next_window;
    FinishedBlock finished;  // the previous block, being written or joined into curves
    tbb::task_group loading, finishing;  // declared after what they use: on unwinding they wait first
    std::size_t b = next_block(blocks, store, 0);
    if (b < blocks.count()) next_window = first_window(blocks, lists, b);
    while (b < blocks.count()) {
        ++stats.blocks;
        Window w = std::move(next_window);
        const std::size_t after = next_block(blocks, store, b + 1);
        if (after < blocks.count()) loading.run([&, after] { next_window = first_window(blocks, lists, after); });
        BlockCurveInput input;
        if (curves) {
            input.block = b;
            input.owned = owned_points(w);
        }
        BlockChoices block = peel_block(context, b, std::move(w), stats);
        add_mutual_deferred(block);
        FinishedBlock now = match_block_choices(b, block, std::move(input), curves != nullptr, cross, blocks, stats);
        finishing.wait();
        finished = std::move(now);
        finishing.run([&] { hand_on_block(finished, runs, curves, stats); });
        done += store.count(b);
        report_progress(options, 0.25 + (curves ? 0.5 : 0.65) * double(done) / double(stats.points));
        loading.wait();
        b = after;
    }
    finishing.wait();
}

// Points per block of the page store.
std::vector<std::uint64_t> block_counts(const Blocks& blocks, const PageStore& store) {
    std::vector<std::uint64_t> counts(blocks.count());
    for (std::size_t b = 0; b < counts.size(); ++b) counts[b] = store.count(b);
    return counts;
}

// The whole streaming run, inside the caller's arena.
StreamStats run(const PointScan& scan, const StreamOptions& options, const Sinks& sinks) {
    StreamStats stats;
    StageClock laps(stats.stages);
    const FirstPass pass = first_pass(scan);
    check_point_count(pass.points);
    stats.points = pass.points;
    laps.lap("bounds");
    report_progress(options, 0.1);
    std::optional<Blocks> blocks;
    try {
        if (pass.points >= 3) blocks = make_blocks(pass, block_points_of(options, sinks.curves != nullptr));
    } catch (const NotTileable&) {
    }
    if (!blocks) {
        run_in_memory(scan, options, sinks, stats);
        return stats;
    }
    const std::string folder = spill_folder(options);
    std::optional<PageStore> store(std::in_place, folder, 2 * blocks->count(), kPageBufferBytes);
    HullCandidates candidates(pass.octagon);
    second_pass(scan, pass.points, *blocks, *store, candidates);
    stats.spill_bytes = store->bytes();
    laps.lap("spill");
    report_progress(options, 0.25);
    GlobalHull hull;
    try {
        hull = candidates.hull();
    } catch (const NotTileable&) {
        run_in_memory(scan, options, sinks, stats);
        return stats;
    }
    stats.hull_vertices = hull.vertices.size();
    laps.lap("hull");
    std::optional<RunOutputs> outputs(std::in_place, folder, sinks, options, *blocks, block_counts(*blocks, *store),
                                      pass.points);
    try {
        peel_blocks(*blocks, *store, hull, options, outputs->runs ? &*outputs->runs : nullptr,
                    outputs->feed ? &*outputs->feed : nullptr, stats);
    } catch (const NotTileable&) {
        stats = StreamStats{};
        stats.points = pass.points;
        outputs.reset();
        run_in_memory(scan, options, sinks, stats);
        return stats;
    }
    store.reset();  // its page-cache pages serve the output's writes
    laps.lap("blocks");
    finish_outputs(*outputs, sinks, options, stats, laps);
    report_progress(options, 1.0);
    return stats;
}

// Nests the store's curves, counts them into stats and hands the store to sink.
void nest_and_hand_over(CurveStore& store, const CurvesSink& sink, StreamStats& stats, StageClock* laps) {
    store.nest();
    if (laps) laps->lap("nesting");
    stats.closed_curves = store.closed();
    stats.open_curves = store.size() - store.closed();
    stats.holes = store.holes();
    stats.isolated_points = store.isolated();
    sink(store);
}

}  // namespace

// The folder for spill files.
std::string spill_folder(const StreamOptions& options) {
    if (!options.tmp_dir.empty()) return options.tmp_dir;
    const char* tmp = std::getenv("TMPDIR");
    return tmp && *tmp ? tmp : "/tmp";
}

// Calls the progress callback with the fraction done.
void report_progress(const StreamOptions& options, double done) {
    if (options.progress) options.progress(done);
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
    stats.vertices = r.stats.input.vertices;
    stats.duplicates = r.stats.input.duplicates;
    stats.output_edges = r.edges.size();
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
    nest_and_hand_over(store, *sinks.curves, stats, nullptr);
}

// Makes a peeled block final, in block order.
FinishedBlock match_block_choices(std::size_t b, BlockChoices& block, BlockCurveInput input, bool with_curves, CrossChoices& cross,
                                  const Blocks& blocks, StreamStats& stats) {
    if (with_curves) input.edge_xy = std::move(block.edge_xy);
    cross.match_block(b, block.cross, blocks, block.edges, with_curves ? &input : nullptr);
    stats.vertices += block.vertices;
    stats.duplicates += block.duplicates;
    FinishedBlock finished;
    finished.edges = std::move(block.edges);
    if (with_curves) {
        std::sort(block.duplicates_of_block.begin(), block.duplicates_of_block.end());
        input.duplicates = std::move(block.duplicates_of_block);
        finished.curves = std::move(input);
    }
    return finished;
}

// Hands a final block's edges to the runs, or its curve input to the feed.
void hand_on_block(FinishedBlock& block, EdgeRuns* runs, CurveFeed* curves, StreamStats& stats) {
    if (runs) runs->add(block.edges);
    if (!curves) return;
    stats.output_edges += block.edges.size();
    block.curves.edges = std::move(block.edges);
    curves->add(block.curves);
    block.curves = BlockCurveInput{};
}

RunOutputs::RunOutputs(const std::string& folder, const Sinks& sinks, const StreamOptions& options,
                       const Blocks& blocks, std::span<const std::uint64_t> block_counts, std::size_t points) {
    if (sinks.edges) runs.emplace(folder, points);
    if (!sinks.curves) return;
    curves.emplace(folder, band_cuts(blocks, block_counts, band_points_of(options)), points);
    feed.emplace(points, blocks.count(), *curves);
}

// After the last block: merges the runs, or nests and hands over the curves.
void finish_outputs(RunOutputs& outputs, const Sinks& sinks, const StreamOptions& options, StreamStats& stats,
                    StageClock& laps) {
    if (outputs.runs) {
        stats.spill_bytes += outputs.runs->bytes();
        outputs.runs->merge(*sinks.edges);
        stats.output_edges = outputs.runs->total();
        laps.lap("merge");
    }
    if (!outputs.curves) return;
    outputs.feed->finish();
    outputs.feed.reset();
    laps.lap("curves");
    outputs.curves->on_progress([&](double done) { report_progress(options, 0.8 + 0.2 * done); });
    nest_and_hand_over(*outputs.curves, *sinks.curves, stats, &laps);
    stats.spill_bytes += outputs.curves->bytes();
    laps.lap("write");
}

}  // namespace detail::stream

StreamStats reconstruct_streaming(const PointScan& scan, const StreamOptions& options, const EdgeSink& sink) {
    return detail::run_in_arena(options.threads, [&] { return detail::stream::run(scan, options, {&sink, nullptr}); });
}

StreamStats reconstruct_streaming_curves(const PointScan& scan, const StreamOptions& options, const CurvesSink& sink) {
    return detail::run_in_arena(options.threads, [&] { return detail::stream::run(scan, options, {nullptr, &sink}); });
}

}  // namespace peel
