// The streaming path: Steps 1-2 for inputs larger than memory, through spill
// files in a temporary folder; the same edges as reconstruct().
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "peel/curves.hpp"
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
    std::size_t closed_curves = 0, open_curves = 0, holes = 0, isolated_points = 0;  // curve runs
    bool fell_back = false;           // degenerate input: run in memory on the global path
    std::vector<StageTime> stages;
};

// Bytes of memory per input point that the in-memory path needs (about; the
// scaling benchmark measures 74): the CLI picks the streaming path from it.
constexpr std::size_t kInMemoryBytesPerPoint = 80;

// The curves of a streaming run, kept on disk until they are written: the
// curves and isolated points of reconstruct() on the same points, in its
// order, started and oriented as there (without μ, ϑ or the chain filter).
class StreamedCurves {
public:
    // One curve with its vertices' coordinates.
    struct Curve {
        CurveKind kind = CurveKind::open;
        int depth = -1;  // closed curves: curves around it; open: -1
        std::span<const PointId> ids;
        std::span<const Point> xy;
        std::size_t index = 0;  // its place in the curve order (the curve id of the outputs)
        int parent = -1;        // closed curves: the index of the enclosing closed curve, or -1
        // Its component is its index: without ϑ, no two curves of a streaming run share a vertex.
    };

    virtual ~StreamedCurves() = default;
    // Curves (closed and open; not the isolated points).
    virtual std::size_t size() const = 0;
    // Isolated points.
    virtual std::size_t isolated() const = 0;
    // Calls visit with each curve and its index, in curve order.
    virtual void for_each_curve(const std::function<void(std::size_t, const Curve&)>& visit) const = 0;
    // Calls visit with every outer boundary and the holes directly inside it,
    // and with every open curve (no holes), in the order of their first curve.
    virtual void for_each_shape(const std::function<void(const Curve&, std::span<const Curve>)>& visit) const = 0;
    // Calls visit with the isolated points in ascending id order, a batch at a time.
    virtual void for_each_isolated(const std::function<void(std::span<const PointId>, std::span<const Point>)>& visit) const = 0;
};

// Receives a streaming run's curves once they are all known, before its
// temporary files go.
using CurvesSink = std::function<void(const StreamedCurves&)>;

// Runs Steps 1-2 on the points scan yields, in memory bounded by the block
// size, and writes the final edges to sink in ascending order: the edges of
// reconstruct() on the same points, without μ, ϑ or the chain filter.
// Temporary files are removed on return and on failure. Throws
// std::runtime_error on spill-file errors (naming the file) and whatever scan throws.
StreamStats reconstruct_streaming(const PointScan& scan, const StreamOptions& options, const EdgeSink& sink);

// The same run, assembling the final edges into curves out of core as the
// blocks are peeled (memory follows the curves not yet closed by the blocks
// done, and about 50 bytes a curve), nesting them band by band in x, then
// handing them to sink. The edges are not merged.
StreamStats reconstruct_streaming_curves(const PointScan& scan, const StreamOptions& options, const CurvesSink& sink);

}  // namespace peel
