// Entry point: picks the global or the tiled path (each assembles its curves with finish_curves).
#include "peel/reconstruct.hpp"

#include <optional>
#include <stdexcept>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "engine/curves/assemble.hpp"
#include "engine/pipeline/stages.hpp"
#include "engine/tile/grid.hpp"
#include "peel/delaunay.hpp"
#include "engine/points/dedup.hpp"
#include "engine/triangulate/global_dt.hpp"

namespace peel {
namespace {

// Fills the curve counts of the stats from the assembled curves.
void count_curves(Reconstruction& r) {
    Stats& stats = r.stats;
    for (const CurveInfo& info : r.curves.info) {
        if (info.kind == CurveKind::open) ++stats.open_curves;
        else ++stats.closed_curves, stats.holes += info.depth % 2;
    }
    stats.isolated_points = r.isolated.size();
    stats.output_edges = r.edges.size();
}

// Runs the chosen path inside the current arena.
Reconstruction run(std::span<const Point> points, const Options& options) {
    Reconstruction r;
    r.stats.points = points.size();
    StageClock clock(r.stats);
    bool done = false;
    if (options.tiles != 1) {
        try {
            run_tiled(points, options, r, clock);
            done = true;
        } catch (const NotTileable&) {
            r = Reconstruction{};  // degenerate input: the global path is exact for anything
            r.stats.points = points.size();
        }
    }
    if (!done) run_global(points, r, clock);
    return r;
}

}  // namespace

void finish_curves(std::span<const Point> points, std::span<const PointId> skipped, Reconstruction& r,
                   StageClock& clock) {
    Assembled assembled = assemble_curves(points, skipped, r.edges);
    r.curves = std::move(assembled.curves);
    r.isolated = std::move(assembled.isolated);
    clock.lap("curves");
    nest_closed_curves(r.curves, points);
    clock.lap("nesting");
    count_curves(r);
}

Reconstruction reconstruct(std::span<const Point> points, const Options& options) {
    if (points.size() >= std::size_t{0xffffffffu}) throw std::invalid_argument("too many points for 32-bit ids");
    if (options.threads == 0) return run(points, options);
    const int threads = static_cast<int>(options.threads);
    // More threads than cores is allowed (oversubscription), as in the oneTBB examples.
    std::optional<tbb::global_control> allow;
    if (threads > tbb::this_task_arena::max_concurrency())
        allow.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    tbb::task_arena arena(threads);
    return arena.execute([&] { return run(points, options); });
}

std::vector<Edge> delaunay_edges(std::span<const Point> points) {
    return triangulate_edges(points, deduplicate(points).vertices);
}

}  // namespace peel
