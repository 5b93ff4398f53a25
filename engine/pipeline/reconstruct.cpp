// Entry point: the μ stage around the chosen path (global or tiled), which
// runs Steps 1-2, the ϑ stage and the curves.
#include "peel/reconstruct.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <stdexcept>

#include "engine/crossings/restore.hpp"
#include "engine/curves/assemble.hpp"
#include "engine/curves/chains.hpp"
#include "engine/curves/faces.hpp"
#include "engine/noise/refine.hpp"
#include "engine/pipeline/arena.hpp"
#include "engine/pipeline/mu_stage.hpp"
#include "engine/pipeline/outliers.hpp"
#include "engine/pipeline/path.hpp"
#include "engine/pipeline/stages.hpp"
#include "engine/points/dedup.hpp"
#include "engine/triangulate/global_dt.hpp"
#include "peel/delaunay.hpp"

namespace peel::detail {
namespace {

// Noise is detected when at least this fraction of the dense vertices has a
// valid flower (bench/noise.py measures the fraction on clean and noisy scenes).
constexpr double kNoiseFlowerFraction = 0.025;
constexpr double kNoiseSameSideFraction = 0.10;
constexpr std::size_t kNoiseMinDenseVertices = 200;

// Fills the curve counts of the stats from the assembled curves.
void count_curves(Reconstruction& r) {
    CurveStats& counts = r.stats.curves;
    for (const CurveInfo& info : r.curves.info) {
        if (info.kind == CurveKind::open) {
            ++counts.open;
        } else {
            ++counts.closed;
            counts.holes += info.depth % 2;
        }
    }
    counts.isolated_points = r.isolated.size();
    r.stats.edges.output = r.edges.size();
}

// The pipeline without μ; with the flower count of the input.
Reconstruction run_plain(std::span<const Point> points, const Options& options) {
    StarSummary unused;
    const Options first = before_theta(options);
    Reconstruction r = run_path(points, first, full_plan(first), unused);
    finish_plain(points, options, ids_except(points.size(), r.duplicates), r);
    return r;
}

// Moves the curves of a run that simplified noise onto the band's middle.
void refine_stage(std::span<const Point> points, Reconstruction& r) {
    if (!(r.stats.mu.distance > 0.0) || r.curves.size() == 0) return;
    const auto t0 = std::chrono::steady_clock::now();
    r.refined = refine_curves(points, ids_except(points.size(), r.duplicates), r.curves, r.stats.mu.distance,
                              r.stats.noise.median_spacing);
    r.stats.mu.refined_vertices = r.refined.points.size();
    r.stats.stages.push_back({"refine", seconds_since(t0)});
}

// Rejects inputs and parameters the engine cannot take.
void check_request(std::span<const Point> points, const Options& options) {
    check_point_count(points.size());
    const auto check = [](const StageParameter& p, const char* name) {
        if (p.mode != StageParameter::Mode::off && p.mode != StageParameter::Mode::automatic &&
            !(p.value > 0.0 && p.value < std::numeric_limits<double>::infinity()))
            throw InvalidOption(name, std::to_string(p.value), "must be a positive finite number");
    };
    check(options.mu, "mu");
    if (options.jump_ratio != 0.0 && !(options.jump_ratio >= 1.0 && std::isfinite(options.jump_ratio)))
        throw InvalidOption("jump_ratio", std::to_string(options.jump_ratio),
                            "must be 0 (off) or a finite number of at least 1");
    check(options.theta, "theta");
    if (options.theta.mode == StageParameter::Mode::spacing_multiple)
        throw InvalidOption("theta", std::to_string(options.theta.value) + "x",
                            "theta is a ratio of edge lengths, not a multiple of the spacing");
}

// The μ stage's part of a run: its centres, removed and duplicate ids and its counts.
Simplification simplification_of(Reconstruction&& r) {
    Simplification s;
    s.centres = std::move(r.centres);
    s.removed = std::move(r.removed);
    s.duplicates = std::move(r.duplicates);
    s.mu = r.stats.mu.distance;
    s.mu_choice = r.stats.mu.choice;
    s.stats = std::move(r.stats);
    return s;
}

}  // namespace

void restore_stage(std::span<const Point> points, const PathPlan& plan, const StarSummary& summary,
                   Reconstruction& r, StageClock& clock) {
    const StageParameter& theta = plan.theta;
    if (!theta.on()) return;
    std::vector<CurveEnd> ends = curve_ends(points.size(), r.edges, summary);
    r.stats.crossings.curve_ends = ends.size();
    const bool automatic = theta.mode == StageParameter::Mode::automatic;
    if (automatic && plan.theta_real_pieces) ends = ends_of_real_curves(points, r.edges, ends);
    const double used = automatic ? automatic_theta(points, ends) : theta.value;
    r.stats.crossings.theta = used;
    if (used > 0.0) r.edges = restore_crossings(points, r.edges, ends, used, r.stats.crossings.added_edges);
    const DegreeCounts degrees = count_degrees(points.size(), r.edges);
    r.stats.crossings.junctions = degrees.junctions;
    r.stats.crossings.loose_ends = degrees.ends;
    clock.lap("theta");
}

void finish_curves(std::span<const Point> points, std::span<const PointId> skipped, const PathPlan& plan,
                   Reconstruction& r, StageClock& clock, const std::function<void()>& edges_read) {
    if (plan.jump_ratio > 0.0) {
        const std::size_t before = r.edges.size();
        r.edges = edges_without_jumps(points, r.edges, plan.jump_ratio);
        r.stats.filtered.jump_edges = before - r.edges.size();
        clock.lap("jumps");
    }
    Assembled assembled =
        assemble_curves(points, skipped, r.edges, plan.drop_chains ? std::function<void()>{} : edges_read);
    if (plan.drop_chains) {
        std::vector<char> drop = spurious_curves(assembled.curves, points);
        r.stats.outliers.edge_ratio = outlier_edge_ratio(assembled.curves, points, drop);
        r.stats.outliers.chains = r.stats.outliers.edge_ratio >= kOutlierEdgeRatio;
        if (plan.drop_chains_when_outliers && !r.stats.outliers.chains) drop.assign(drop.size(), 0);
        r.stats.filtered.dropped_curves = static_cast<std::size_t>(std::count(drop.begin(), drop.end(), char{1}));
        if (r.stats.filtered.dropped_curves > 0) {
            const std::size_t before = r.edges.size();
            r.edges = edges_without(r.edges, assembled.curves, drop);
            r.stats.filtered.dropped_edges = before - r.edges.size();
            assembled = assemble_curves(points, skipped, r.edges);
        }
        clock.lap("chains");
    }
    r.curves = std::move(assembled.curves);
    r.isolated = std::move(assembled.isolated);
    clock.lap("curves");
    nest_closed_curves(r.curves, points);
    clock.lap("nesting");
    count_curves(r);
}

namespace {

// The junctions and the faces through them, from the final curves (in input
// ids, whichever path and passes made them).
void faces_stage(std::span<const Point> points, Reconstruction& r) {
    r.junctions = junctions_of(r.curves);
    if (r.junctions.empty()) return;
    const auto t0 = std::chrono::steady_clock::now();
    r.faces = junction_faces(points, r.curves);
    r.stats.crossings.faces = r.faces.size();
    r.stats.stages.push_back({"faces", seconds_since(t0)});
}

}  // namespace

}  // namespace peel::detail

namespace peel {

using detail::check_request;
using detail::deduplicate;
using detail::faces_stage;
using detail::mu_distance;
using detail::record_selection;
using detail::refine_stage;
using detail::retain_of;
using detail::run_in_arena;
using detail::run_plain;
using detail::select;
using detail::simplification_of;
using detail::simplify_and_reconstruct;
using detail::Stars;
using detail::stars_with_spacing;
using detail::triangulate_edges;

// Fewer than 4 vertices, or all of them on a line (the triangulation a path:
// as many edges as vertices less one), have no fan to read noise from; under
// 200 dense vertices, a drawing's ends and corners read like noise (the 16
// ends among the 112 dense vertices of the paper's clean Figure 14e).
bool noise_verdict(const Stats& stats) {
    if (stats.input.vertices < 4 || stats.edges.delaunay + 1 <= stats.input.vertices) return false;
    const double dense = double(stats.noise.dense_vertices);
    return stats.noise.dense_vertices >= detail::kNoiseMinDenseVertices &&
           double(stats.noise.dense_flower_vertices) >= detail::kNoiseFlowerFraction * dense &&
           double(stats.noise.dense_same_side_vertices) >= detail::kNoiseSameSideFraction * dense;
}

void with_threads(unsigned threads, const std::function<void()>& work) {
    run_in_arena(threads, [&] {
        work();
        return 0;
    });
}

Reconstruction reconstruct(std::span<const Point> points, const Options& options) {
    check_request(points, options);
    return run_in_arena(options.threads, [&] {
        // The tiled path may hand the edges over early; every other run hands them over here.
        bool handed = false;
        Options run = options;
        if (options.edges_ready)
            run.edges_ready = [&](std::span<const Edge> edges) {
                options.edges_ready(edges);
                handed = true;
            };
        Reconstruction r = run.mu.on() ? simplify_and_reconstruct(points, run, stars_with_spacing(points, run)).second
                                       : run_plain(points, run);
        if (options.refine) refine_stage(points, r);
        faces_stage(points, r);
        if (options.edges_ready && !handed) options.edges_ready(r.edges);
        return r;
    });
}

Simplification simplify(std::span<const Point> points, const Options& options) {
    check_request(points, options);
    if (!options.mu.on()) throw InvalidOption("mu", "off", "simplify needs mu");
    return run_in_arena(options.threads, [&] {
        const Stars stars = stars_with_spacing(points, options);
        if (options.mu.mode == StageParameter::Mode::automatic)
            return simplification_of(simplify_and_reconstruct(points, options, stars).second);
        const double mu = mu_distance(options.mu, stars.base.stats.noise.median_spacing);
        Reconstruction r;
        r.stats.stages = stars.base.stats.stages;
        record_selection(stars, select(points, stars, mu, retain_of(options)), r);
        return simplification_of(std::move(r));
    });
}

std::vector<Edge> delaunay_edges(std::span<const Point> points) {
    return triangulate_edges(points, deduplicate(points).vertices);
}

}  // namespace peel
