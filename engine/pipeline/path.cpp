// The path choice, and passes over subsets of the input renamed back to input ids.
#include "engine/pipeline/path.hpp"

#include <algorithm>
#include <iterator>

#include <tbb/parallel_for.h>

#include "engine/tile/grid.hpp"

namespace peel::detail {
namespace {

// The points with the given ids, in that order.
std::vector<Point> gather(std::span<const Point> points, std::span<const PointId> ids) {
    std::vector<Point> out(ids.size());
    tbb::parallel_for(std::size_t{0}, ids.size(), [&](std::size_t i) { out[i] = points[ids[i]]; });
    return out;
}

// Renames a reconstruction of gathered points to the original ids. The map is
// increasing, so sorted edges and isolated points stay sorted.
void rename_to(Reconstruction& r, std::span<const PointId> ids) {
    tbb::parallel_for(std::size_t{0}, r.edges.size(), [&](std::size_t i) {
        r.edges[i] = Edge{ids[r.edges[i].a], ids[r.edges[i].b]};
    });
    tbb::parallel_for(std::size_t{0}, r.curves.ids.size(), [&](std::size_t i) { r.curves.ids[i] = ids[r.curves.ids[i]]; });
    for (PointId& p : r.isolated) p = ids[p];
}

}  // namespace

PathPlan full_plan(const Options& options) {
    PathPlan plan;
    plan.theta = options.theta;
    plan.drop_chains = options.drop_chains;
    plan.drop_chains_when_outliers = options.drop_chains_when_outliers;
    plan.jump_ratio = options.jump_ratio;
    if (!options.drop_chains) plan.edges_ready = options.edges_ready;  // with the filter the edges come last
    return plan;
}

Reconstruction run_path(std::span<const Point> points, const Options& options, const PathPlan& plan,
                        StarSummary& summary) {
    Reconstruction r;
    r.stats.input.points = points.size();
    StageClock clock(r.stats.stages);
    if (options.path != Options::Path::global) {
        try {
            run_tiled(points, options, plan, r, clock, summary);
            r.stats.noise.detected = noise_verdict(r.stats);
            return r;
        } catch (const NotTileable&) {
            r = Reconstruction{};  // degenerate input: the global path is exact for anything
            r.stats.input.points = points.size();
        }
    }
    run_global(points, plan, r, clock, summary);
    r.stats.noise.detected = noise_verdict(r.stats);
    return r;
}

std::vector<PointId> ids_except(std::size_t n, std::span<const PointId> skipped) {
    std::vector<PointId> ids;
    ids.reserve(n - skipped.size());
    std::size_t next = 0;
    for (PointId p = 0; p < n; ++p) {
        if (next < skipped.size() && skipped[next] == p) ++next;
        else ids.push_back(p);
    }
    return ids;
}

Reconstruction reconstruct_ids(std::span<const Point> points, const Options& options, std::span<const PointId> ids,
                               bool centres) {
    Options inner = options;
    inner.mu = {};
    inner.edges_ready = {};
    const std::vector<Point> subset = gather(points, ids);
    StarSummary unused;
    PathPlan plan = full_plan(inner);
    plan.theta_real_pieces = !centres;
    Reconstruction r = run_path(subset, inner, plan, unused);
    rename_to(r, ids);
    return r;
}

std::vector<PointId> ids_minus(std::span<const PointId> from, std::span<const PointId> without) {
    std::vector<PointId> out;
    out.reserve(from.size());
    std::set_difference(from.begin(), from.end(), without.begin(), without.end(), std::back_inserter(out));
    return out;
}

std::vector<PointId> ids_union(std::span<const PointId> a, std::span<const PointId> b) {
    std::vector<PointId> out;
    out.reserve(a.size() + b.size());
    std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
    return out;
}

void add_pass_time(Stats& s, const Stats& pass) {
    s.tiling.triangulated_points += pass.tiling.triangulated_points;
    s.tiling.certification_rounds += pass.tiling.certification_rounds;
    double seconds = 0.0;
    for (const StageTime& t : pass.stages) seconds += t.seconds;
    if (s.stages.empty() || s.stages.back().name != "outliers") s.stages.push_back({"outliers", 0.0});
    s.stages.back().seconds += seconds;
}

void adopt_later_pass(Reconstruction& r, Reconstruction&& pass) {
    r.edges = std::move(pass.edges);
    r.curves = std::move(pass.curves);
    r.isolated = std::move(pass.isolated);
    Stats& s = r.stats;
    const Stats& p = pass.stats;
    // The input, noise, μ and outlier facts stay the first pass's.
    s.edges = p.edges;
    s.curves = p.curves;
    s.crossings = p.crossings;
    s.filtered = p.filtered;
    add_pass_time(s, p);
}

}  // namespace peel::detail
