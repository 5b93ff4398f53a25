// The streaming path: Steps 1-2 for inputs larger than memory, through spill
// files in a temporary folder; the same edges as reconstruct().
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "peel/reconstruct.hpp"
#include "peel/types.hpp"

namespace peel {

// Hands consecutive chunks of the input, in id order, to the visitor; called
// once per pass (twice). Its exceptions pass through the streaming path.
using PointScan = std::function<void(const std::function<void(std::span<const Point>)>& visit)>;

// Receives the final edges in ascending order, a batch at a time.
using EdgeSink = std::function<void(std::span<const Edge>)>;

// How to run the streaming path.
struct StreamOptions {
    unsigned threads = 0;                   // 0: all cores
    std::size_t tile_points = Options{}.tile_points;  // tiles inside a block, as on the tiled path
    std::string tmp_dir;                    // where the spill folder goes; empty: $TMPDIR or /tmp
    std::size_t memory_mb = 1024;           // the budget the block size is chosen from
    std::size_t block_points = 0;           // points per block; 0: from memory_mb
    std::function<void(double)> progress;   // called with the fraction done, if set
};

// What one streaming run did.
struct StreamStats {
    std::size_t points = 0;
    std::size_t duplicates = 0;
    std::size_t vertices = 0;
    std::size_t output_edges = 0;
    std::size_t blocks = 0;           // blocks of the block grid that hold points
    std::size_t windows = 0;          // windows triangulated (blocks plus regrown ones)
    std::size_t regrown = 0;          // windows regrown because a star reached past them
    std::size_t window_points = 0;    // points loaded into windows, halos included
    std::size_t largest_window = 0;   // points of the largest window
    std::size_t hull_vertices = 0;    // vertices of the global hull
    std::uint64_t spill_bytes = 0;    // bytes written to the spill folder
    bool fell_back = false;           // degenerate input: run in memory on the global path
    std::vector<StageTime> stages;
};

// Bytes of memory per input point that the in-memory path needs (about; the
// scaling benchmark measures 74): the CLI picks the streaming path from it.
constexpr std::size_t kInMemoryBytesPerPoint = 80;

// Runs Steps 1-2 on the points scan yields, in memory bounded by the block
// size, and writes the final edges to sink in ascending order: the edges of
// reconstruct() on the same points, without μ, ϑ or the chain filter.
// Temporary files are removed on return and on failure. Throws
// std::runtime_error on spill-file errors (naming the file) and whatever scan throws.
StreamStats reconstruct_streaming(const PointScan& scan, const StreamOptions& options, const EdgeSink& sink);

}  // namespace peel
