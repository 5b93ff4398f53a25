// Entry point: the μ stage around the chosen path (global or tiled), which
// runs Steps 1-2, the ϑ stage and the curves.
#include "peel/reconstruct.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <iterator>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "engine/crossings/restore.hpp"
#include "engine/curves/assemble.hpp"
#include "engine/curves/chains.hpp"
#include "engine/curves/faces.hpp"
#include "engine/geometry/edge_order.hpp"
#include "engine/noise/centres.hpp"
#include "engine/noise/refine.hpp"
#include "engine/pipeline/arena.hpp"
#include "engine/pipeline/stages.hpp"
#include "engine/points/dedup.hpp"
#include "engine/tile/grid.hpp"
#include "engine/triangulate/global_dt.hpp"
#include "peel/delaunay.hpp"

namespace peel {
namespace {

// Noise is detected when at least this fraction of the dense vertices has a
// valid flower (bench/noise.py measures the fraction on clean and noisy scenes).
constexpr double kNoiseFlowerFraction = 0.025;
constexpr double kNoiseSameSideFraction = 0.10;
constexpr std::size_t kNoiseMinDenseVertices = 200;

// `--mu auto` weighs the plain output against the centres at these multiples
// of the median spacing, smallest first, by their fragments (open curves and
// isolated points); see choose_mu.
constexpr double kAutoMuMultiples[] = {2, 3, 4, 6, 8, 12, 16, 24, 32};

// A μ is only a candidate of `--mu auto` when its centres cover the input: at
// most kMaxFarFraction of the vertices lies farther than kCoverReach μ from
// every centre. A clean stretch of curve has no flowers, so the centres alone
// would drop it; inside a noise band every point is that close to a centre.
constexpr double kCoverReach = 4.0;
constexpr double kMaxFarFraction = 0.02;

// `--mu auto` goes on to a larger μ while it cuts the fragments and keeps the
// curves' length: a larger μ that mends a broken band joins pieces and
// straightens the zig-zag of the centres a little (Figure 20c: 3675, 3019,
// 2820 from 2x to 4x), one that merges nearby curves or rubs out small ones
// loses a curve's length at once. It stops where a try keeps less than this
// share of the last one's length. A try is kept only when it cuts the kept
// one's fragments by kMinFragmentCut (a μ past the band's width merges curves
// more than it mends them: on the mixed scene at 2·10^4 points, 82, 78, 71
// fragments from 8x to 16x while rings merge; a thick ring's 44, 34, 11, 8, 0).
constexpr double kMinLengthKept = 0.8;
constexpr double kMinFragmentCut = 0.2;
// Tries in a row that may cut less before `--mu auto` stops: the fragments of
// the smaller μ are few and noisy (a thick ring's 40, 33, then 11).
constexpr int kWeakTries = 2;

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

// The plan of a run through Steps 1-2 to the curves, with the options' ϑ and chain filter.
PathPlan full_plan(const Options& options) {
    PathPlan plan;
    plan.theta = options.theta;
    plan.drop_chains = options.drop_chains;
    plan.jump_ratio = options.jump_ratio;
    if (!options.drop_chains) plan.edges_ready = options.edges_ready;  // with the filter the edges come last
    return plan;
}

// Runs the chosen path inside the current arena and gives the noise verdict;
// summary comes back by id.
Reconstruction run_path(std::span<const Point> points, const Options& options, const PathPlan& plan,
                        StarSummary& summary) {
    Reconstruction r;
    r.stats.points = points.size();
    StageClock clock(r.stats.stages);
    if (options.path != Options::Path::global) {
        try {
            run_tiled(points, options, plan, r, clock, summary);
            r.stats.noise_detected = noise_verdict(r.stats);
            return r;
        } catch (const NotTileable&) {
            r = Reconstruction{};  // degenerate input: the global path is exact for anything
            r.stats.points = points.size();
        }
    }
    run_global(points, plan, r, clock, summary);
    r.stats.noise_detected = noise_verdict(r.stats);
    return r;
}

// The ids in [0, n) that are not in `skipped` (ascending).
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

// Rounds of the outlier loop (--drop-chains): each finds the outliers of the
// last reconstruction and reconstructs without them. More rounds changed little
// (four, before the second probe: precision 0.9771 -> 0.9776 at 60 % outliers
// on 10^5 curve points, for 40 % more time); probing both spur lengths in one
// probe was cheaper but took out curve samples on dense outliers.
constexpr std::size_t kOutlierRounds = 2;

// Steps 1-2, ϑ and curves on the vertices with the given ids (ascending), renamed to input ids;
// centres: they are μ centres (see PathPlan::theta_real_pieces).
Reconstruction reconstruct_ids(std::span<const Point> points, const Options& options, std::span<const PointId> ids,
                               bool centres = false) {
    Options inner = options;
    inner.mu = {}, inner.edges_ready = {};
    const std::vector<Point> subset = gather(points, ids);
    StarSummary unused;
    PathPlan plan = full_plan(inner);
    plan.theta_real_pieces = !centres;
    Reconstruction r = run_path(subset, inner, plan, unused);
    rename_to(r, ids);
    return r;
}

// The ids of `from` that are not in `without` (both ascending).
std::vector<PointId> ids_minus(std::span<const PointId> from, std::span<const PointId> without) {
    std::vector<PointId> out;
    out.reserve(from.size());
    std::set_difference(from.begin(), from.end(), without.begin(), without.end(), std::back_inserter(out));
    return out;
}

// The ids in either list (both ascending).
std::vector<PointId> ids_union(std::span<const PointId> a, std::span<const PointId> b) {
    std::vector<PointId> out;
    out.reserve(a.size() + b.size());
    std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
    return out;
}

// Adds the work of a later pass (points triangulated, its time as the "outliers" stage) to s.
void add_pass_time(Stats& s, const Stats& pass) {
    s.triangulated_points += pass.triangulated_points, s.certification_rounds += pass.certification_rounds;
    double seconds = 0.0;
    for (const StageTime& t : pass.stages) seconds += t.seconds;
    if (s.stages.empty() || s.stages.back().name != "outliers") s.stages.push_back({"outliers", 0.0});
    s.stages.back().seconds += seconds;
}

// Takes the graph, the curves and their counts from a later pass into r, which
// keeps the counts of its input (points, vertices, flowers, noise verdict).
void adopt_pass(Reconstruction& r, Reconstruction&& pass) {
    r.edges = std::move(pass.edges), r.curves = std::move(pass.curves), r.isolated = std::move(pass.isolated);
    Stats& s = r.stats;
    const Stats& p = pass.stats;
    s.delaunay_edges = p.delaunay_edges, s.step1_edges = p.step1_edges, s.output_edges = p.output_edges;
    s.closed_curves = p.closed_curves, s.open_curves = p.open_curves, s.holes = p.holes;
    s.theta = p.theta, s.curve_ends = p.curve_ends, s.crossing_edges = p.crossing_edges;
    s.junctions = p.junctions, s.loose_ends = p.loose_ends;
    s.dropped_curves = p.dropped_curves, s.dropped_edges = p.dropped_edges, s.jump_edges = p.jump_edges;
    add_pass_time(s, p);
}

// The tail vertices of the spur candidates, ascending.
std::vector<PointId> tails_of(std::span<const SpurCandidate> candidates) {
    std::vector<PointId> tails;
    for (const SpurCandidate& c : candidates)
        tails.insert(tails.end(), c.tail.begin(), c.tail.end());
    std::sort(tails.begin(), tails.end());
    tails.erase(std::unique(tails.begin(), tails.end()), tails.end());
    return tails;
}

// The candidates of a probe (engine/curves/chains.hpp) that it confirms: all
// of them and the vertices `also` (ascending) are left out of the vertices
// `ids` of r and the rest reconstructed; a tail is a spur when its hub goes on
// along a curve that turns less than it turned towards the tail, a detour
// vertex is an outlier when its curve joins the samples beside it.
std::vector<PointId> probe_outliers(std::span<const Point> points, const Options& options,
                                    std::span<const PointId> ids, Reconstruction& r, const NeighbourTable& graph,
                                    std::span<const SpurCandidate> tails, std::span<const DetourCandidate> detours,
                                    std::span<const PointId> also) {
    if (tails.empty() && detours.empty()) return {};
    std::vector<PointId> left_out = tails_of(tails);
    for (const DetourCandidate& d : detours) left_out.push_back(d.vertex);
    std::sort(left_out.begin(), left_out.end());
    left_out = ids_union(left_out, also);
    left_out.erase(std::unique(left_out.begin(), left_out.end()), left_out.end());
    Reconstruction probe = reconstruct_ids(points, options, ids_minus(ids, left_out));
    add_pass_time(r.stats, probe.stats);
    const NeighbourTable after = neighbour_table(points.size(), probe.edges);
    return ids_union(confirmed_spurs(points, tails, graph, after), confirmed_detours(detours, after));
}

// The tails that share no vertex with `taken` (ascending), hub included.
std::vector<SpurCandidate> tails_apart(std::vector<SpurCandidate> tails, std::span<const PointId> taken) {
    const auto in = [&](PointId v) { return std::binary_search(taken.begin(), taken.end(), v); };
    std::erase_if(tails, [&](const SpurCandidate& c) {
        return in(c.hub) || std::any_of(c.tail.begin(), c.tail.end(), in);
    });
    return tails;
}

// The outliers of r (a reconstruction of the vertices `ids`), by two probes:
// the first tests tails of one vertex, long tails and detours (and a long
// tail's vertices but the one that attaches it are outliers whatever the probe
// says); the second, with what the first found left out too, tails of two vertices.
std::vector<PointId> find_outliers(std::span<const Point> points, const Options& options,
                                   std::span<const PointId> ids, Reconstruction& r) {
    const NeighbourTable graph = neighbour_table(points.size(), r.edges);
    std::vector<SpurCandidate> tails = spur_candidates(graph, 1);
    std::vector<SpurCandidate> long_tails = long_tail_candidates(points, graph);
    const std::vector<PointId> runs = long_edge_runs(long_tails);
    tails.insert(tails.end(), std::make_move_iterator(long_tails.begin()), std::make_move_iterator(long_tails.end()));
    const std::vector<DetourCandidate> detours = detour_candidates(points, graph);
    const std::vector<PointId> first =
        ids_union(probe_outliers(points, options, ids, r, graph, tails, detours, {}), runs);
    const std::vector<SpurCandidate> pairs = tails_apart(spur_candidates(graph, kMaxSpurLength), first);
    return ids_union(first, probe_outliers(points, options, ids, r, graph, pairs, {}, first));
}

// With the chain filter: takes outliers (spurs and tails hanging off curves,
// detours in them) out and reconstructs the rest of r's vertices (ids,
// ascending) again, until none is found or after kOutlierRounds rounds. The
// outliers become isolated points.
// Each pass reconstructs a subset, so every path agrees on the result.
void remove_outliers(std::span<const Point> points, const Options& options, std::vector<PointId> ids,
                     Reconstruction& r) {
    if (!options.drop_chains) return;
    std::vector<PointId> outliers;
    for (std::size_t round = 0; round < kOutlierRounds; ++round) {
        const std::vector<PointId> found = find_outliers(points, options, ids, r);
        if (found.empty()) break;
        ids = ids_minus(ids, found);
        outliers = ids_union(outliers, found);
        adopt_pass(r, reconstruct_ids(points, options, ids));
        ++r.stats.outlier_rounds;
    }
    r.isolated = ids_union(r.isolated, outliers);
    r.stats.isolated_points = r.isolated.size();
    r.stats.outliers = outliers.size();
    r.outliers = std::move(outliers);
}

// True when the chain filter and `--theta auto` run together: ϑ then comes
// after the filter and the outlier rounds, among the curves they kept (before
// them, outliers' chains joined to curves at made-up crossings survive the filter).
bool theta_after_filter(const Options& options) {
    return options.drop_chains && options.theta.mode == StageParameter::Mode::automatic;
}

// The options of the passes before ϑ: without ϑ when it comes after the filter.
Options before_theta(const Options& options) {
    Options first = options;
    if (theta_after_filter(options)) first.theta = {};
    return first;
}

// The first pass of the μ stage: the input's stars, without Steps 1-2.
struct Stars {
    Reconstruction base;   // duplicates, vertex and flower counts, stage times
    StarSummary summary;   // by id
    std::vector<PointId> vertices;
};

// Triangulates the input for its flowers (and spacing when μ needs it); under
// `--mu auto` the same pass also runs the plain pipeline's first pass, which
// is choose_mu's first try (see plain_try), so the input is triangulated once.
Stars read_stars(std::span<const Point> points, const Options& options) {
    const bool automatic = options.mu.mode == StageParameter::Mode::automatic;
    Options first = before_theta(options);
    first.mu = {}, first.edges_ready = {};
    PathPlan plan = automatic ? full_plan(first) : PathPlan{};
    plan.needs.flowers = true;
    plan.needs.nearest = options.mu.mode != StageParameter::Mode::value;
    plan.curves = automatic;
    Stars stars;
    stars.base = run_path(points, options, plan, stars.summary);
    stars.vertices = ids_except(points.size(), stars.base.duplicates);
    return stars;
}

// The selected centres and the vertices they cover, for one μ.
struct Selection {
    double mu = 0.0;
    std::vector<PointId> centres;   // ascending
    std::vector<PointId> removed;   // ascending
    std::vector<PointId> retained;  // ascending: the centres (and the uncovered vertices when kept)
    std::size_t uncovered = 0;      // uncovered vertices kept
};

// Runs the greedy selection and splits the vertices (docs/design.md §7): the
// centres are the simplified set; keep_uncovered adds the vertices that no
// centre's disc covers, as the paper's text does.
Selection select(std::span<const Point> points, const Stars& stars, double mu, bool keep_uncovered) {
    Selection s;
    s.mu = mu;
    std::vector<PointId> candidates;
    for (PointId p : stars.vertices)
        if (stars.summary.flower[p]) candidates.push_back(p);
    s.centres = select_centres(points, candidates, mu);
    if (!keep_uncovered) {
        s.retained = s.centres;
        s.removed = ids_minus(stars.vertices, s.centres);
        return s;
    }
    const std::vector<std::uint8_t> covered = covered_by_centres(points, stars.vertices, s.centres, mu);
    for (PointId p : stars.vertices) (covered[p] ? s.removed : s.retained).push_back(p);
    s.uncovered = s.retained.size() - s.centres.size();
    return s;
}

// Copies the facts of the μ stage into a result.
void record_selection(const Stars& stars, const Selection& s, Reconstruction& r) {
    r.duplicates = stars.base.duplicates;
    r.centres = s.centres;
    r.removed = s.removed;
    Stats& st = r.stats;
    const Stats& in = stars.base.stats;
    st.points = in.points, st.duplicates = in.duplicates, st.vertices = in.vertices;
    st.flower_vertices = in.flower_vertices, st.noise_detected = in.noise_detected;
    st.dense_vertices = in.dense_vertices, st.dense_flower_vertices = in.dense_flower_vertices;
    st.dense_same_side_vertices = in.dense_same_side_vertices;
    st.median_spacing = in.median_spacing;
    st.mu = s.mu, st.centres = s.centres.size(), st.simplified_away = s.removed.size();
    st.uncovered = s.uncovered;
}

// After the filter: the vertices on r's curves reconstructed once more, with
// ϑ and without the filter; every other vertex of ids (r's vertices,
// ascending) stays isolated and, left out of the last Steps 1-2, is an outlier.
void restore_among_curves(std::span<const Point> points, const Options& options, std::span<const PointId> ids,
                          Reconstruction& r, bool centres) {
    if (!theta_after_filter(options) || r.curves.ids.empty()) return;
    std::vector<PointId> on_curves(r.curves.ids.begin(), r.curves.ids.end());
    std::sort(on_curves.begin(), on_curves.end());
    on_curves.erase(std::unique(on_curves.begin(), on_curves.end()), on_curves.end());
    Options last = options;
    last.drop_chains = false;
    Reconstruction joined = reconstruct_ids(points, last, on_curves, centres);
    const std::size_t dropped_curves = r.stats.dropped_curves, dropped_edges = r.stats.dropped_edges;
    std::vector<PointId> isolated = ids_union(r.isolated, joined.isolated);
    adopt_pass(r, std::move(joined));
    // Every vertex the last pass left out is one the final Steps 1-2 did not see: an outlier.
    r.outliers = ids_minus(ids, on_curves);
    r.isolated = std::move(isolated);
    r.stats.isolated_points = r.isolated.size();
    r.stats.outliers = r.outliers.size();
    r.stats.dropped_curves = dropped_curves, r.stats.dropped_edges = dropped_edges;
}

// Steps 1-2, ϑ and curves on the retained vertices, renamed to input ids; outliers taken out when asked.
// The chain filter does not run on μ centres: the polygon through a band's
// centres zig-zags by nature and would read as outlier chains (--auto on a
// band of half-width 1: Hausdorff 280 spacings with it, the centres' curve without).
Reconstruction reconstruct_retained(std::span<const Point> points, const Options& options, const Selection& s) {
    Options own = options;
    if (s.mu > 0.0) own.drop_chains = false;
    const Options first = before_theta(own);
    Reconstruction r = reconstruct_ids(points, first, s.retained, s.mu > 0.0);
    remove_outliers(points, first, s.retained, r);
    restore_among_curves(points, own, s.retained, r, s.mu > 0.0);
    return r;
}

// The μ distance a value or spacing multiple asks for.
double mu_distance(const StageParameter& mu, double spacing) {
    return mu.mode == StageParameter::Mode::spacing_multiple ? mu.value * spacing : mu.value;
}

// Seconds since t0.
double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Reconstructs one selection and gives it the μ stage's facts and times.
Reconstruction reconstruct_selection(std::span<const Point> points, const Options& options, const Stars& stars,
                                     const Selection& s, double select_seconds) {
    Reconstruction r = reconstruct_retained(points, options, s);
    std::vector<StageTime> stages = stars.base.stats.stages;
    stages.push_back({"mu-select", select_seconds});
    stages.insert(stages.end(), r.stats.stages.begin(), r.stats.stages.end());
    r.stats.stages = std::move(stages);
    r.stats.triangulated_points += stars.base.stats.triangulated_points;
    r.stats.retained_flower_vertices = r.stats.flower_vertices;
    record_selection(stars, s, r);
    return r;
}

// The plain pipeline's passes after its first: the outlier rounds (with the
// chain filter), then ϑ among the curves they kept (see theta_after_filter).
void finish_plain(std::span<const Point> points, const Options& options, std::span<const PointId> vertices,
                  Reconstruction& r) {
    remove_outliers(points, before_theta(options), {vertices.begin(), vertices.end()}, r);
    restore_among_curves(points, options, vertices, r, false);
}

// choose_mu's plain try: what run_plain gives, from the stars pass's own
// Steps 1-2 (read_stars ran the plain plan under --mu auto).
Reconstruction plain_try(std::span<const Point> points, const Options& options, const Stars& stars,
                         const Selection& plain) {
    Reconstruction r = stars.base;
    finish_plain(points, options, stars.vertices, r);
    r.stats.retained_flower_vertices = r.stats.flower_vertices;
    record_selection(stars, plain, r);
    return r;
}

// The pieces a reconstruction breaks into: open curves and isolated points.
std::size_t fragments(const Stats& s) { return s.open_curves + s.isolated_points; }

// The total length of edges.
double edge_length(std::span<const Point> points, std::span<const Edge> edges) {
    double length = 0.0;
    for (const Edge& e : edges) length += std::sqrt(squared_length(points[e.a], points[e.b]));
    return length;
}

// The vertices farther than kCoverReach μ from every centre.
std::size_t far_vertices(std::span<const Point> points, const Stars& stars, const Selection& s) {
    const std::vector<std::uint8_t> near = covered_by_centres(points, stars.vertices, s.centres, kCoverReach * s.mu);
    std::size_t n = 0;
    for (PointId p : stars.vertices) n += near[p];
    return stars.vertices.size() - s.centres.size() - n;
}

// A number in the shortest form that reads back, for the reasons.
std::string shortest(double v) {
    char text[32];
    return std::string(text, std::to_chars(text, text + sizeof text, v).ptr);
}

// `--mu auto`: the plain output, then the centres at each multiple of the
// spacing that covers the input, smallest first: a try is kept when it cuts
// the kept one's fragments by kMinFragmentCut, and the tries stop after
// kWeakTries in a row that do not or at one that keeps less than
// kMinLengthKept of the last one's length; the last try kept wins when it
// has fewer fragments than the plain output. (The fewest
// fragments outright would favour the largest μ, which merges nearby curves
// and rubs out small ones.) Says why in stats.mu_choice.
std::pair<Selection, Reconstruction> choose_mu(std::span<const Point> points, const Options& options,
                                               const Stars& stars) {
    const Stats& input = stars.base.stats;
    Selection plain{0.0, {}, {}, stars.vertices, 0};
    std::pair<Selection, Reconstruction> best{plain, plain_try(points, options, stars, plain)};
    const std::size_t plain_fragments = fragments(best.second.stats);
    if (!input.noise_detected || input.median_spacing <= 0.0 || plain_fragments == 0) {
        best.second.stats.mu_choice = input.noise_detected ? "plain: 0 fragments" : "no noise detected";
        return best;
    }
    std::optional<std::pair<Selection, Reconstruction>> kept;
    double kept_multiple = 0.0, last_length = 0.0;
    int weak_tries = 0;
    std::string tried;
    for (double multiple : kAutoMuMultiples) {
        const auto t0 = std::chrono::steady_clock::now();
        Selection s = select(points, stars, multiple * input.median_spacing, options.keep_uncovered);
        const std::size_t far = options.keep_uncovered ? 0 : far_vertices(points, stars, s);
        const double seconds = seconds_since(t0);
        tried += "; " + shortest(multiple) + "x: ";
        if (double(far) > kMaxFarFraction * double(stars.vertices.size())) {
            tried += std::to_string(far) + " points far from the centres";
            continue;
        }
        Reconstruction r = reconstruct_selection(points, options, stars, s, seconds);
        const std::size_t now = fragments(r.stats);
        const double length = edge_length(points, r.edges);
        tried += std::to_string(now) + " fragments, length " + shortest(std::round(length));
        if (kept && length < kMinLengthKept * last_length) break;
        last_length = length;
        if (kept && double(now) > (1.0 - kMinFragmentCut) * double(fragments(kept->second.stats))) {
            if (++weak_tries == kWeakTries) break;
            continue;
        }
        weak_tries = 0;
        kept.emplace(std::move(s), std::move(r));
        kept_multiple = multiple;
        if (now == 0) break;
    }
    std::string why = "plain";
    if (kept && fragments(kept->second.stats) < plain_fragments) {
        best = std::move(*kept);
        why = shortest(kept_multiple) + "x";
    }
    best.second.stats.mu_choice = why + " (plain " + std::to_string(plain_fragments) + " fragments" + tried + ")";
    return best;
}

// Selects and reconstructs at the μ asked for, or as `--mu auto` chooses.
std::pair<Selection, Reconstruction> simplify_and_reconstruct(std::span<const Point> points, const Options& options,
                                                              const Stars& stars) {
    if (options.mu.mode == StageParameter::Mode::automatic) return choose_mu(points, options, stars);
    const auto t0 = std::chrono::steady_clock::now();
    Selection s = select(points, stars, mu_distance(options.mu, stars.base.stats.median_spacing), options.keep_uncovered);
    const double seconds = seconds_since(t0);
    Reconstruction r = reconstruct_selection(points, options, stars, s, seconds);
    return {std::move(s), std::move(r)};
}

// Reads the input's stars and its spacing when μ needs it.
Stars read_stars_and_spacing(std::span<const Point> points, const Options& options) {
    Stars stars = read_stars(points, options);
    if (!stars.summary.nearest.empty())
        stars.base.stats.median_spacing = median_spacing(points, stars.vertices, stars.summary.nearest);
    return stars;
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
    if (!(r.stats.mu > 0.0) || r.curves.size() == 0) return;
    const auto t0 = std::chrono::steady_clock::now();
    r.refined = refine_curves(points, ids_except(points.size(), r.duplicates), r.curves, r.stats.mu);
    r.stats.refined_vertices = r.refined.points.size();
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
    s.mu = r.stats.mu;
    s.mu_choice = r.stats.mu_choice;
    s.stats = std::move(r.stats);
    return s;
}

}  // namespace

void restore_stage(std::span<const Point> points, const PathPlan& plan, const StarSummary& summary,
                   Reconstruction& r, StageClock& clock) {
    const StageParameter& theta = plan.theta;
    if (!theta.on()) return;
    std::vector<CurveEnd> ends = curve_ends(points.size(), r.edges, summary);
    r.stats.curve_ends = ends.size();
    const bool automatic = theta.mode == StageParameter::Mode::automatic;
    if (automatic && plan.theta_real_pieces) ends = ends_of_real_curves(points, r.edges, ends);
    const double used = automatic ? automatic_theta(points, ends) : theta.value;
    r.stats.theta = used;
    if (used > 0.0) r.edges = restore_crossings(points, r.edges, ends, used, r.stats.crossing_edges);
    const DegreeCounts degrees = count_degrees(points.size(), r.edges);
    r.stats.junctions = degrees.junctions, r.stats.loose_ends = degrees.ends;
    clock.lap("theta");
}

void finish_curves(std::span<const Point> points, std::span<const PointId> skipped, const PathPlan& plan,
                   Reconstruction& r, StageClock& clock, const std::function<void()>& edges_read) {
    if (plan.jump_ratio > 0.0) {
        const std::size_t before = r.edges.size();
        r.edges = edges_without_jumps(points, r.edges, plan.jump_ratio);
        r.stats.jump_edges = before - r.edges.size();
        clock.lap("jumps");
    }
    Assembled assembled =
        assemble_curves(points, skipped, r.edges, plan.drop_chains ? std::function<void()>{} : edges_read);
    if (plan.drop_chains) {
        const std::vector<char> drop = spurious_curves(assembled.curves, points);
        r.stats.dropped_curves = static_cast<std::size_t>(std::count(drop.begin(), drop.end(), char{1}));
        if (r.stats.dropped_curves > 0) {
            const std::size_t before = r.edges.size();
            r.edges = edges_without(r.edges, assembled.curves, drop);
            r.stats.dropped_edges = before - r.edges.size();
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

// Fewer than 4 vertices, or all of them on a line (the triangulation a path:
// as many edges as vertices less one), have no fan to read noise from; under
// 200 dense vertices, a drawing's ends and corners read like noise (the 16
// ends among the 112 dense vertices of the paper's clean Figure 14e).
bool noise_verdict(const Stats& stats) {
    if (stats.vertices < 4 || stats.delaunay_edges + 1 <= stats.vertices) return false;
    const double dense = double(stats.dense_vertices);
    return stats.dense_vertices >= kNoiseMinDenseVertices &&
           double(stats.dense_flower_vertices) >= kNoiseFlowerFraction * dense &&
           double(stats.dense_same_side_vertices) >= kNoiseSameSideFraction * dense;
}

namespace {

// The junctions and the faces through them, from the final curves (in input
// ids, whichever path and passes made them).
void faces_stage(std::span<const Point> points, Reconstruction& r) {
    r.junctions = junctions_of(r.curves);
    if (r.junctions.empty()) return;
    const auto t0 = std::chrono::steady_clock::now();
    r.faces = junction_faces(points, r.curves);
    r.stats.faces = r.faces.size();
    r.stats.stages.push_back({"faces", seconds_since(t0)});
}

}  // namespace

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
            run.edges_ready = [&](std::span<const Edge> edges) { options.edges_ready(edges), handed = true; };
        Reconstruction r = run.mu.on() ? simplify_and_reconstruct(points, run, read_stars_and_spacing(points, run)).second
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
        const Stars stars = read_stars_and_spacing(points, options);
        if (options.mu.mode == StageParameter::Mode::automatic)
            return simplification_of(simplify_and_reconstruct(points, options, stars).second);
        const double mu = mu_distance(options.mu, stars.base.stats.median_spacing);
        Reconstruction r;
        r.stats.stages = stars.base.stats.stages;
        record_selection(stars, select(points, stars, mu, options.keep_uncovered), r);
        return simplification_of(std::move(r));
    });
}

std::vector<Edge> delaunay_edges(std::span<const Point> points) {
    return triangulate_edges(points, deduplicate(points).vertices);
}

}  // namespace peel
