// peel-mpi: `peel reconstruct --stream` across MPI ranks, writing the same
// bytes for any number of ranks (docs/mpi.md).
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "engine/mpi/stream_ranks.hpp"
#include "options.hpp"
#include "outputs.hpp"
#include "peel/io/atomic_file.hpp"
#include "peel/io/error.hpp"
#include "peel/io/point_stream.hpp"
#include "peel/io/writers.hpp"
#include "peel/stream.hpp"
#include "progress.hpp"
#include "report.hpp"

namespace {

using namespace peel;
namespace mpi = peel::detail::mpi;  // the engine's rank layer (engine/mpi)

constexpr int kExitOk = 0;
constexpr int kExitIo = 1;
constexpr int kExitUsage = 2;

constexpr const char* kHelp =
    "usage: mpirun -np N peel-mpi reconstruct INPUT... -o OUTPUT [options]\n\n"
    "The streaming path of `peel reconstruct --stream` across MPI ranks: the same\n"
    "output bytes for every N. Options are those of peel reconstruct (--threads per rank,\n"
    "--memory per rank); --report adds every rank's seconds, traffic and memory.\n"
    "exit codes: 0 success, 1 input/output error, 2 usage error\n";

// Refuses what the streaming path (or running on several ranks) cannot do, as `peel reconstruct --stream` does.
void check_streamable(const cli::ReconstructArgs& args, io::Format format) {
    if (const std::string blocker = cli::streaming_blocker(args, format); !blocker.empty()) throw cli::UsageError(blocker);
    if (args.output == "-") throw cli::UsageError("peel-mpi writes a file, not standard output (-)");
    if (std::count(args.inputs.begin(), args.inputs.end(), "-") > 0)
        throw cli::UsageError("peel-mpi reads files that every rank opens, not standard input (-)");
}

// The ranks of this run on this node (Open MPI's OMPI_COMM_WORLD_LOCAL_SIZE; 1 without it): they share its memory.
double ranks_on_this_node() {
    const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
    return local ? std::max(1.0, std::atof(local)) : 1.0;
}

// The progress every rank reports once its points are routed (engine/mpi/stream_ranks.cpp).
constexpr double kRoutedProgress = 0.25;

// TEST ONLY (tests/mpi/faults.sh): the rank named by PEEL_MPI_TEST_KILL_RANK
// kills itself with SIGKILL once its points are routed, so that the test can
// check what a rank that dies leaves behind. -1 (no rank) without it. Not an
// option for users: nothing else reads it.
int test_rank_to_kill() {
    const char* rank = std::getenv("PEEL_MPI_TEST_KILL_RANK");
    return rank && *rank ? std::atoi(rank) : -1;
}

// A rank's part of the inputs split by bytes (text and ascii PLY by lines).
class BytePart : public mpi::SharePart {
public:
    BytePart(const std::vector<std::string>& paths, int rank, int ranks) : part_(paths, rank, ranks) {}
    std::vector<std::uint64_t> count() override { return part_.count(); }
    std::uint64_t place(std::span<const std::uint64_t> before, std::span<const std::uint64_t> totals) override {
        return part_.place(before, totals);
    }
    void scan(const std::function<void(std::span<const Point>)>& visit) const override { part_.scan(visit); }

private:
    io::InputPart part_;
};

// The inputs as the ranks read them: record ranges where the headers give the
// counts, else byte ranges; a whole reading for rank 0's in-memory fallback.
mpi::ShareInput share_input(const io::PointStream& input, const std::vector<std::string>& paths) {
    mpi::ShareInput share;
    const std::optional<std::vector<std::uint64_t>> counts = input.record_counts();
    if (counts) {
        std::uint64_t total = 0;
        for (std::uint64_t c : *counts) total += c;
        share.points = total;
        share.scan = [&input, total](std::uint64_t first, std::uint64_t last, const auto& visit) {
            input.scan_records(first, std::min(last, total), visit);
        };
        return share;
    }
    share.part = [&paths](int rank, int ranks) { return std::make_unique<BytePart>(paths, rank, ranks); };
    share.scan = [&input](std::uint64_t first, std::uint64_t last, const auto& visit) {
        std::uint64_t id = 0;
        input.scan([&](std::span<const Point> chunk) {
            const std::uint64_t lo = std::max(first, id), hi = std::min(last, id + chunk.size());
            if (lo < hi) visit(chunk.subspan(lo - id, hi - lo));
            id += chunk.size();
        });
    };
    return share;
}

// The largest over the mean of the ranks' block points (1: balanced).
double imbalance(const mpi::RanksReport& report) {
    double most = 0.0, sum = 0.0;
    for (const mpi::RankStats& r : report.ranks) {
        most = std::max(most, double(r.block_points));
        sum += double(r.block_points);
    }
    return sum > 0.0 ? most * double(report.ranks.size()) / sum : 1.0;
}

// The ranks' part of the JSON report.
std::string ranks_json(const mpi::RanksReport& report) {
    std::ostringstream out;
    out.precision(6);
    out << "  \"imbalance\": " << imbalance(report) << ",\n  \"ranks\": [";
    for (std::size_t k = 0; k < report.ranks.size(); ++k) {
        const mpi::RankStats& r = report.ranks[k];
        out << (k ? "," : "") << "\n    {\"rank\": " << r.rank << ", \"share_points\": " << r.share_points
            << ", \"block_points\": " << r.block_points << ", \"blocks\": " << r.blocks
            << ", \"points_sent\": " << r.points_sent << ", \"points_received\": " << r.points_received
            << ", \"bytes_sent\": " << r.bytes_sent << ", \"bytes_received\": " << r.bytes_received
            << ", \"gather_bytes\": " << r.gather_bytes
            << ", \"fetch_rounds\": " << r.fetch_rounds << ", \"fetched_cells\": " << r.fetched_cells
            << ", \"windows\": " << r.windows << ", \"peak_rss_kb\": " << r.peak_rss_kb << ", \"seconds\": {";
        for (std::size_t s = 0; s < r.stages.size(); ++s)
            out << (s ? ", " : "") << "\"" << r.stages[s].name << "\": " << r.stages[s].seconds;
        out << "}}";
    }
    out << "\n  ]\n}\n";
    return out.str();
}

// peel's streaming report with the ranks added as its last members.
std::string report_json(const cli::ReconstructArgs& args, const StreamStats& stats, const mpi::RanksReport& report) {
    std::string json = cli::stream_report_json(args, stats);
    const std::size_t end = json.find_last_of('}');
    json.resize(end);
    while (!json.empty() && (json.back() == '\n' || json.back() == ' ')) json.pop_back();
    return json + ",\n" + ranks_json(report);
}

// One line per rank for the summary.
std::string ranks_text(const mpi::RanksReport& report) {
    std::ostringstream out;
    out.precision(3);
    for (const mpi::RankStats& r : report.ranks) {
        double seconds = 0.0;
        for (const StageTime& t : r.stages) seconds += t.seconds;
        out << "peel-mpi: rank " << r.rank << ": " << r.block_points << " points in " << r.blocks << " blocks, sent "
            << r.points_sent << " points (" << r.bytes_sent / 1024 << " KiB), received " << r.points_received
            << " points, " << r.fetch_rounds << " fetch rounds, peak " << r.peak_rss_kb / 1024 << " MiB, " << std::fixed
            << seconds << " s\n";
        out.unsetf(std::ios::fixed);
    }
    out << "peel-mpi: imbalance " << imbalance(report) << "\n";
    return out.str();
}

// Runs the ranks with the sinks of the output format (rank 0 writes the file).
StreamStats run_ranks(const cli::ReconstructArgs& args, io::Format format, const io::WriteOptions& writing,
                      const io::PointStream& input, const StreamOptions& options, mpi::RanksReport& report) {
    const bool root = mpi::this_rank() == 0;
    const mpi::ShareInput share = share_input(input, args.inputs);
    if (io::streams_curves(format)) {
        const CurvesSink sink = [&](const StreamedCurves& curves) { io::write_streamed_curves(args.output, format, curves, writing); };
        return mpi::reconstruct_streaming_ranks(share, options, nullptr, &sink, report);
    }
    if (format == io::Format::png) {  // the two passes PngStreamWriter takes, then the curves
        std::optional<io::PngStreamWriter> picture;
        if (root) picture.emplace(args.output, writing);
        const CurvesSink sink = [&](const StreamedCurves& curves) {
            for (int pass = 0; pass < 2; ++pass) {
                input.scan([&](std::span<const Point> chunk) { picture->add_points(chunk); });
                picture->end_pass();
            }
            picture->draw(curves);
        };
        const StreamStats stats = mpi::reconstruct_streaming_ranks(share, options, nullptr, &sink, report);
        mpi::on_rank_0_then_agree([&] { picture->commit(); });
        return stats;
    }
    std::optional<io::StreamWriter> output;
    if (root) output.emplace(args.output, format, args.tmp, writing.crs);
    bool points_written = format == io::Format::edges;  // .obj and .ply: every point before the first edge
    const auto write_points = [&] {
        if (!points_written) input.scan([&](std::span<const Point> chunk) { output->write_points(chunk); });
        points_written = true;
    };
    const EdgeSink sink = [&](std::span<const Edge> edges) {
        write_points();
        output->write_edges(edges);
    };
    const StreamStats stats = mpi::reconstruct_streaming_ranks(share, options, &sink, nullptr, report);
    mpi::on_rank_0_then_agree([&] {
        write_points();
        output->commit();
    });
    return stats;
}

// `peel-mpi reconstruct`.
int run_reconstruct(const std::vector<std::string_view>& argv) {
    const cli::ReconstructArgs args = cli::parse_reconstruct(argv);
    const io::Format format = cli::output_format(args);
    check_streamable(args, format);
    io::WriteOptions writing = cli::write_options(args, format);
    const bool root = mpi::this_rank() == 0;
    mpi::on_rank_0_then_agree([&] {  // a UsageError is an InvalidOption: every rank exits 2
        std::vector<std::string> outputs{args.output};
        if (!args.report.empty()) outputs.push_back(args.report);
        for (const std::string& output : outputs) io::check_output(output);
        cli::carry_input_crs(args, format, writing);
    });
    const io::PointStream input(args.inputs);
    StreamOptions options;
    options.threads = args.engine.threads;
    options.tile_points = args.engine.tile_points;
    options.tmp_dir = args.tmp;
    options.memory_mb = cli::memory_budget_mb(args, ranks_on_this_node());
    options.block_points = args.block_points;
    const bool show_progress = root && (args.progress || (!args.quiet && ::isatty(STDERR_FILENO)));
    cli::ProgressLine progress(show_progress ? stderr : nullptr);
    const bool dies = mpi::this_rank() == test_rank_to_kill();
    if (root || dies)
        options.progress = [&progress, root, dies](double done) {
            if (dies && done >= kRoutedProgress) std::raise(SIGKILL);  // test only, see test_rank_to_kill
            if (root) progress.update(done);
        };
    mpi::RanksReport report;
    const StreamStats stats = run_ranks(args, format, writing, input, options, report);
    progress.finish();
    if (!args.report.empty()) mpi::on_rank_0_then_agree([&] { cli::write_text_file(args.report, report_json(args, stats, report)); });
    if (root && !args.quiet) std::cerr << cli::stream_summary_text(args, stats) << ranks_text(report);
    return kExitOk;
}

// Dispatches a command line.
int run(const std::vector<std::string_view>& args) {
    if (args.empty()) throw cli::UsageError("missing COMMAND (peel-mpi reconstruct INPUT... -o OUTPUT)");
    const std::vector<std::string_view> rest(args.begin() + 1, args.end());
    const bool help = std::find(rest.begin(), rest.end(), "--help") != rest.end() ||
                      std::find(rest.begin(), rest.end(), "-h") != rest.end();
    if (args[0] == "help" || args[0] == "--help" || args[0] == "-h" || (args[0] == "reconstruct" && help)) {
        if (mpi::this_rank() == 0) std::cout << kHelp << "\n" << cli::reconstruct_help();
        return kExitOk;
    }
    if (args[0] == "reconstruct") return run_reconstruct(rest);
    throw cli::UsageError("unknown command \"" + std::string(args[0]) + "\" (peel-mpi has reconstruct)");
}

// Prints a failure once (rank 0), as peel prints it.
int fail(const char* message, int code) {
    if (mpi::this_rank() == 0) std::cerr << "peel-mpi: " << message << "\n";
    return code;
}

}  // namespace

int main(int argc, char** argv) {
    const mpi::Session session(argc, argv);
    try {
        return run(std::vector<std::string_view>(argv + 1, argv + argc));
    } catch (const mpi::RanksFailed& e) {
        return fail(e.what(), e.usage ? kExitUsage : kExitIo);
    } catch (const peel::InvalidOption& e) {  // cli::UsageError among them: the same arguments on every rank
        return fail(e.what(), kExitUsage);
    } catch (const std::exception& e) {
        // A rank-local failure outside the agreed steps: no other rank can be told in turn.
        std::cerr << "peel-mpi: rank " << mpi::this_rank() << ": " << e.what() << "\n";
        mpi::abort_ranks(kExitIo);
    }
}
