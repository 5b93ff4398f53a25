// The steps of a streaming run that peel and peel-mpi share: the spill
// folder, the in-memory fallback, finishing the peeled blocks in block order
// (cross choices matched, edges into runs or curves) and the end of the run.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "engine/pipeline/stages.hpp"
#include "engine/stream/block_peel.hpp"
#include "engine/stream/blocks.hpp"
#include "engine/stream/cross_choices.hpp"
#include "engine/stream/curve_feed.hpp"
#include "engine/stream/curve_store.hpp"
#include "engine/stream/edge_runs.hpp"
#include "peel/stream.hpp"

namespace peel::detail::stream {

// Where a streaming run's results go: edges in order, or curves.
struct Sinks {
    const EdgeSink* edges = nullptr;
    const CurvesSink* curves = nullptr;
};

// The folder for spill files.
std::string spill_folder(const StreamOptions& options);

// Calls the progress callback, when the options have one, with the fraction done.
void report_progress(const StreamOptions& options, double done);

// Reads every point and runs the in-memory path: for degenerate input (collinear, overflowing).
void run_in_memory(const PointScan& scan, const StreamOptions& options, const Sinks& sinks, StreamStats& stats);

// A block whose edges are final: its edges and, with curves, its curve input.
struct FinishedBlock {
    std::vector<Edge> edges;
    BlockCurveInput curves;
};

// Makes a peeled block final, in block order: its cross choices matched with
// the blocks before it (curves: input holds block b and its owned points).
FinishedBlock match_block_choices(std::size_t b, BlockChoices& block, BlockCurveInput input, bool with_curves, CrossChoices& cross,
                                  const Blocks& blocks, StreamStats& stats);

// Hands a final block's edges to the runs, or its curve input to the feed.
void hand_on_block(FinishedBlock& block, EdgeRuns* runs, CurveFeed* curves, StreamStats& stats);

// What a run writes its blocks' results into: edge runs, or the curves.
struct RunOutputs {
    std::optional<EdgeRuns> runs;
    std::optional<CurveStore> curves;
    std::optional<CurveFeed> feed;

    // Opens the outputs the sinks ask for (block_counts: points per block).
    RunOutputs(const std::string& folder, const Sinks& sinks, const StreamOptions& options, const Blocks& blocks,
               std::span<const std::uint64_t> block_counts, std::size_t points);
};

// After the last block: merges the runs into the edge sink, or nests the
// curves and hands them to the curve sink.
void finish_outputs(RunOutputs& outputs, const Sinks& sinks, const StreamOptions& options, StreamStats& stats,
                    StageClock& laps);

}  // namespace peel::detail::stream
