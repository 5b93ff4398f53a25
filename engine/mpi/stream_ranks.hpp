// peel-mpi's streaming run across the ranks of MPI_COMM_WORLD (docs/mpi.md):
// the same output bytes as the streaming path for any number of ranks. No
// MPI type appears here; MPI is called in stream_ranks.cpp only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "peel/stream.hpp"
#include "peel/types.hpp"

namespace peel::detail::mpi {

// One rank's part of inputs split by bytes (io::InputPart: text and ascii
// PLY in line-aligned byte ranges), placed after the counts of the parts before it.
class SharePart {
public:
    virtual ~SharePart() = default;
    // Two numbers a file, lines and units (text data lines, PLY records,
    // points), summed over ranks to place the parts. Does not throw.
    virtual std::vector<std::uint64_t> count() = 0;
    // Places the part (before: the sums of the lower ranks' counts, totals: of
    // all ranks'); returns its points, which follow those of the lower ranks.
    virtual std::uint64_t place(std::span<const std::uint64_t> before, std::span<const std::uint64_t> totals) = 0;
    // Calls visit with its points in id order; throws what the readers throw,
    // with the file's line and record numbers.
    virtual void scan(const std::function<void(std::span<const Point>)>& visit) const = 0;
};

// The input as the ranks read it: the point files taken as one sequence, each
// rank its own share of ids [first, last).
struct ShareInput {
    // The number of points, when the headers give it (NPY, LAS, binary PLY):
    // then each rank reads the records of ids [r·n/N, (r+1)·n/N).
    std::optional<std::uint64_t> points;
    // Calls visit with the points of ids [first, last) in id order (last may
    // be past the end). Throws what the readers throw (IoError naming the file and line or record).
    std::function<void(std::uint64_t first, std::uint64_t last, const std::function<void(std::span<const Point>)>& visit)>
        scan;
    // Without points (text or ascii PLY among the inputs): rank r of N reads
    // part(r, N), whose ids follow from the counts of the parts before it.
    std::function<std::unique_ptr<SharePart>(int rank, int ranks)> part;
};

// What one rank did, for --report.
struct RankStats {
    int rank = 0;
    std::uint64_t share_points = 0;     // the points of its share of the input
    std::uint64_t block_points = 0;     // the points of the blocks it owns
    std::uint64_t blocks = 0;           // blocks it owns that hold points
    std::uint64_t points_sent = 0;      // points routed or sent in replies to other ranks
    std::uint64_t points_received = 0;  // points routed to it or fetched from other ranks
    std::uint64_t bytes_sent = 0;       // every byte it sent (routing, requests, replies, blocks to rank 0)
    std::uint64_t bytes_received = 0;
    std::uint64_t gather_bytes = 0;     // of those, the block records sent to (received by) rank 0
    std::uint64_t fetch_rounds = 0;     // request and reply rounds for windows reaching past its blocks
    std::uint64_t fetched_cells = 0;    // occupancy cells whose points it fetched from other ranks
    std::uint64_t windows = 0, regrown = 0;
    std::uint64_t peak_rss_kb = 0;      // its peak resident memory
    std::vector<StageTime> stages;      // its stage seconds
};

// Every rank's numbers, on rank 0 (empty on the others).
struct RanksReport {
    std::vector<RankStats> ranks;
};

// A failure every rank agrees on: the message of the first rank that failed
// (in input order for bad input); usage (exit 2) or not (exit 1).
struct RanksFailed : std::runtime_error {
    RanksFailed(const std::string& message, bool usage_error) : std::runtime_error(message), usage(usage_error) {}
    bool usage;
};

// MPI for the life of the object (MPI_Init_thread, funneled: only the thread
// that called it calls MPI; then MPI_Finalize).
class Session {
public:
    Session(int& argc, char**& argv);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;
};

// This process's rank and the number of ranks.
int this_rank();
int rank_count();

// Runs the streaming path across the ranks: every rank calls it with the same
// input and options; the sinks are called on rank 0 only, with the edges (or
// curves) of reconstruct_streaming (reconstruct_streaming_curves) on the
// whole input. Rank 0 gets the run's stats and every rank's report. Throws
// RanksFailed on every rank when any rank fails before rank 0 gathers the
// results; a failure of rank 0 after that aborts every rank (MPI_Abort).
StreamStats reconstruct_streaming_ranks(const ShareInput& input, const StreamOptions& options, const EdgeSink* edges,
                                        const CurvesSink* curves, RanksReport& report);

// Runs step on rank 0 only, then throws RanksFailed on every rank when it
// threw (InvalidOption: a usage error): for checks before the run.
void on_rank_0_then_agree(const std::function<void()>& step);

// Ends every rank at once with the exit code (MPI_Abort): for a failure no
// other rank can be told about in turn.
[[noreturn]] void abort_ranks(int code);

}  // namespace peel::detail::mpi
