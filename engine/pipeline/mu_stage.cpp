// Centres at a μ, reconstructed; `--mu auto` weighs the tries by their fragments and length.
#include "engine/pipeline/mu_stage.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <optional>

#include "engine/geometry/edge_order.hpp"
#include "engine/noise/centres.hpp"
#include "engine/pipeline/outliers.hpp"
#include "engine/pipeline/path.hpp"
#include "engine/pipeline/stages.hpp"

namespace peel::detail {
namespace {

// `--mu auto` weighs the plain output against the centres at these multiples
// of the median spacing, smallest first, by their fragments (open curves and
// isolated points); see choose_mu.
constexpr double kAutoMuMultiples[] = {2, 3, 4, 6, 8, 12, 16, 24, 32};

// `--mu auto` goes on to a larger μ while it cuts the fragments: a try is kept
// only when it cuts the kept one's fragments by kMinFragmentCut (a μ past the
// band's width merges curves more than it mends them: on the mixed scene at
// 4·10^4 points and half-width 4, 169, 76, 161, 183 fragments from 4x to 12x).
// (A rule on the curves' length as well, to stop where nearby curves merge,
// stopped the net's tries early: the net of a thick band at a small μ fills
// it in two dimensions, and its length falls fast as μ grows, 818, 668, 578,
// 456 from 2x to 6x on a ring of half-width 1.5.)
constexpr double kMinFragmentCut = 0.2;
// Tries in a row that may cut less before `--mu auto` stops: the fragments of
// the smaller μ are few and noisy (a thick ring's 40, 33, then 11).
constexpr int kWeakTries = 2;

// Triangulates the input for its flowers (and spacing when μ needs it); under
// `--mu auto` the same pass also runs the plain pipeline's first pass, which
// is choose_mu's first try (see plain_try), so the input is triangulated once.
Stars triangulate_stars(std::span<const Point> points, const Options& options) {
    const bool automatic = options.mu.mode == StageParameter::Mode::automatic;
    Options first = before_theta(options);
    first.mu = {};
    first.edges_ready = {};
    PathPlan plan = automatic ? full_plan(first) : PathPlan{};
    plan.needs.flowers = true;
    plan.needs.nearest = options.mu.mode != StageParameter::Mode::value || options.refine;  // the fit's windows
    plan.curves = automatic;
    Stars stars;
    stars.base = run_path(points, options, plan, stars.summary);
    stars.vertices = ids_except(points.size(), stars.base.duplicates);
    return stars;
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

// Reconstructs one selection and gives it the μ stage's facts and times.
Reconstruction reconstruct_selection(std::span<const Point> points, const Options& options, const Stars& stars,
                                     const Selection& s, double select_seconds) {
    Reconstruction r = reconstruct_retained(points, options, s);
    std::vector<StageTime> stages = stars.base.stats.stages;
    stages.push_back({"mu-select", select_seconds});
    stages.insert(stages.end(), r.stats.stages.begin(), r.stats.stages.end());
    r.stats.stages = std::move(stages);
    r.stats.tiling.triangulated_points += stars.base.stats.tiling.triangulated_points;
    r.stats.mu.retained_flower_vertices = r.stats.noise.flower_vertices;
    record_selection(stars, s, r);
    return r;
}

// choose_mu's plain try: what run_plain gives, from the stars pass's own
// Steps 1-2 (triangulate_stars ran the plain plan under --mu auto).
Reconstruction plain_try(std::span<const Point> points, const Options& options, const Stars& stars,
                         const Selection& plain) {
    Reconstruction r = stars.base;
    finish_plain(points, options, stars.vertices, r);
    r.stats.mu.retained_flower_vertices = r.stats.noise.flower_vertices;
    record_selection(stars, plain, r);
    return r;
}

// The pieces a reconstruction breaks into: open curves and isolated points.
std::size_t fragments(const Stats& s) { return s.curves.open + s.curves.isolated_points; }

// A number in the shortest form that reads back, for the reasons.
std::string shortest(double v) {
    char text[32];
    return std::string(text, std::to_chars(text, text + sizeof text, v).ptr);
}

// `--mu auto`: the plain output, then the net at each multiple of the
// spacing, smallest first: a try is kept when it cuts the kept one's
// fragments by kMinFragmentCut, and the tries stop at one without fragments
// or after kWeakTries in a row that cut less; the last try kept wins when it
// has fewer fragments than the plain output. (The fewest fragments outright
// would favour the largest μ, which merges nearby curves and rubs out small
// ones.) Says why in stats.mu.choice.
std::pair<Selection, Reconstruction> choose_mu(std::span<const Point> points, const Options& options,
                                               const Stars& stars) {
    const Stats& input = stars.base.stats;
    Selection plain{0.0, {}, {}, stars.vertices, 0};
    std::pair<Selection, Reconstruction> best{plain, plain_try(points, options, stars, plain)};
    const std::size_t plain_fragments = fragments(best.second.stats);
    if (!input.noise.detected || input.noise.median_spacing <= 0.0 || plain_fragments == 0) {
        best.second.stats.mu.choice = input.noise.detected ? "plain: 0 fragments" : "no noise detected";
        return best;
    }
    const Retain retain = retain_of(options);
    std::optional<std::pair<Selection, Reconstruction>> kept;
    double kept_multiple = 0.0;
    int weak_tries = 0;
    std::string tried;
    for (double multiple : kAutoMuMultiples) {
        const auto t0 = std::chrono::steady_clock::now();
        Selection s = select(points, stars, multiple * input.noise.median_spacing, retain);
        const double seconds = seconds_since(t0);
        tried += "; " + shortest(multiple) + "x: ";
        Reconstruction r = reconstruct_selection(points, options, stars, s, seconds);
        const std::size_t now = fragments(r.stats);
        tried += std::to_string(now) + " fragments";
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
    best.second.stats.mu.choice = why + " (plain " + std::to_string(plain_fragments) + " fragments" + tried + ")";
    return best;
}

}  // namespace

Retain retain_of(const Options& options) {
    if (options.keep_uncovered) return Retain::uncovered;
    return options.net || options.mu.mode == StageParameter::Mode::automatic ? Retain::net : Retain::centres;
}

Selection select(std::span<const Point> points, const Stars& stars, double mu, Retain retain) {
    Selection s;
    s.mu = mu;
    // The net's greedy pass takes the flowers first, so its flower centres are the centres'.
    s.centres = select_centres(points, retain == Retain::net ? std::span<const PointId>(stars.by_priority)
                                                             : stars.flowers_by_priority(),
                               mu);
    if (retain == Retain::net)
        for (PointId c : s.centres) s.net_centres += !stars.summary.flower[c];
    if (retain != Retain::uncovered) {
        s.retained = s.centres;
        s.removed = ids_minus(stars.vertices, s.centres);
        return s;
    }
    const std::vector<std::uint8_t> covered = covered_by_centres(points, stars.vertices, s.centres, mu);
    for (PointId p : stars.vertices) (covered[p] ? s.removed : s.retained).push_back(p);
    s.uncovered = s.retained.size() - s.centres.size();
    return s;
}

void record_selection(const Stars& stars, const Selection& s, Reconstruction& r) {
    r.duplicates = stars.base.duplicates;
    r.centres = s.centres;
    r.removed = s.removed;
    Stats& st = r.stats;
    const Stats& in = stars.base.stats;
    st.input = in.input;
    st.noise = in.noise;
    st.mu.distance = s.mu;
    st.mu.centres = s.centres.size();
    st.mu.simplified_away = s.removed.size();
    st.mu.uncovered = s.uncovered;
    st.mu.net_centres = s.net_centres;
}

double mu_distance(const StageParameter& mu, double spacing) {
    return mu.mode == StageParameter::Mode::spacing_multiple ? mu.value * spacing : mu.value;
}

std::pair<Selection, Reconstruction> simplify_and_reconstruct(std::span<const Point> points, const Options& options,
                                                              const Stars& stars) {
    if (options.mu.mode == StageParameter::Mode::automatic) return choose_mu(points, options, stars);
    const auto t0 = std::chrono::steady_clock::now();
    Selection s = select(points, stars, mu_distance(options.mu, stars.base.stats.noise.median_spacing), retain_of(options));
    const double seconds = seconds_since(t0);
    Reconstruction r = reconstruct_selection(points, options, stars, s, seconds);
    return {std::move(s), std::move(r)};
}

Stars stars_with_spacing(std::span<const Point> points, const Options& options) {
    Stars stars = triangulate_stars(points, options);
    if (!stars.summary.nearest.empty())
        stars.base.stats.noise.median_spacing = median_spacing(points, stars.vertices, stars.summary.nearest);
    const auto t0 = std::chrono::steady_clock::now();
    const bool net = retain_of(options) == Retain::net;
    std::vector<PointId> flowers, others;
    for (PointId p : stars.vertices) {
        if (stars.summary.flower[p])
            flowers.push_back(p);
        else if (net)
            others.push_back(p);
    }
    stars.by_priority = in_priority_order(points, flowers);
    stars.flowers = stars.by_priority.size();
    const std::vector<PointId> rest = in_priority_order(points, others);  // empty without the net
    stars.by_priority.insert(stars.by_priority.end(), rest.begin(), rest.end());
    stars.base.stats.stages.push_back({"mu-order", seconds_since(t0)});
    return stars;
}

}  // namespace peel::detail
