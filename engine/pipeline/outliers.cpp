// Outlier probes: candidates left out, the rest reconstructed, and those the
// reconstruction confirms taken out for good.
#include "engine/pipeline/outliers.hpp"

#include <algorithm>
#include <iterator>

#include "engine/curves/chains.hpp"
#include "engine/pipeline/path.hpp"

namespace peel::detail {
namespace {

// Rounds of the outlier loop (--drop-chains): each finds the outliers of the
// last reconstruction and reconstructs without them. More rounds changed little
// (four, before the second probe: precision 0.9771 -> 0.9776 at 60 % outliers
// on 10^5 curve points, for 40 % more time); probing both spur lengths in one
// probe was cheaper but took out curve samples on dense outliers.
constexpr std::size_t kOutlierRounds = 2;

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
std::vector<SpurCandidate> tails_clear_of(std::vector<SpurCandidate> tails, std::span<const PointId> taken) {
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
    const std::vector<SpurCandidate> pairs = tails_clear_of(spur_candidates(graph, kMaxSpurLength), first);
    return ids_union(first, probe_outliers(points, options, ids, r, graph, pairs, {}, first));
}

}  // namespace

void remove_outliers(std::span<const Point> points, const Options& options, std::vector<PointId> ids,
                     Reconstruction& r) {
    if (!options.drop_chains) return;
    std::vector<PointId> outliers;
    for (std::size_t round = 0; round < kOutlierRounds; ++round) {
        const std::vector<PointId> found = find_outliers(points, options, ids, r);
        if (found.empty()) break;
        ids = ids_minus(ids, found);
        outliers = ids_union(outliers, found);
        adopt_later_pass(r, reconstruct_ids(points, options, ids));
        ++r.stats.outliers.rounds;
    }
    r.isolated = ids_union(r.isolated, outliers);
    r.stats.curves.isolated_points = r.isolated.size();
    r.stats.outliers.taken_out = outliers.size();
    r.outliers = std::move(outliers);
}

bool theta_after_filter(const Options& options) {
    return options.drop_chains && options.theta.mode == StageParameter::Mode::automatic;
}

Options before_theta(const Options& options) {
    Options first = options;
    if (theta_after_filter(options)) first.theta = {};
    return first;
}

void restore_among_curves(std::span<const Point> points, const Options& options, std::span<const PointId> ids,
                          Reconstruction& r, bool centres) {
    if (!theta_after_filter(options) || r.curves.ids.empty()) return;
    std::vector<PointId> on_curves(r.curves.ids.begin(), r.curves.ids.end());
    std::sort(on_curves.begin(), on_curves.end());
    on_curves.erase(std::unique(on_curves.begin(), on_curves.end()), on_curves.end());
    Options last = options;
    last.drop_chains = false;
    Reconstruction joined = reconstruct_ids(points, last, on_curves, centres);
    const std::size_t dropped_curves = r.stats.filtered.dropped_curves, dropped_edges = r.stats.filtered.dropped_edges;
    std::vector<PointId> isolated = ids_union(r.isolated, joined.isolated);
    adopt_later_pass(r, std::move(joined));
    // Every vertex the last pass left out is one the final Steps 1-2 did not see: an outlier.
    r.outliers = ids_minus(ids, on_curves);
    r.isolated = std::move(isolated);
    r.stats.curves.isolated_points = r.isolated.size();
    r.stats.outliers.taken_out = r.outliers.size();
    r.stats.filtered.dropped_curves = dropped_curves;
    r.stats.filtered.dropped_edges = dropped_edges;
}

void finish_plain(std::span<const Point> points, const Options& options, std::span<const PointId> vertices,
                  Reconstruction& r) {
    if (options.drop_chains && options.drop_chains_when_outliers) {
        Options decided = options;  // the first pass's verdict holds for every later pass
        decided.drop_chains_when_outliers = false;
        decided.drop_chains = r.stats.outliers.chains;
        if (decided.drop_chains) {
            finish_plain(points, decided, vertices, r);
        } else if (theta_after_filter(options)) {
            adopt_later_pass(r, reconstruct_ids(points, decided, vertices));  // the first pass left ϑ for later
        }
        return;
    }
    remove_outliers(points, before_theta(options), {vertices.begin(), vertices.end()}, r);
    restore_among_curves(points, options, vertices, r, false);
}

}  // namespace peel::detail
