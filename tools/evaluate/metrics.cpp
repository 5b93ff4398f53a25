// Edge matching and curve distances of a reconstruction against ground truth.
#include "peel/evaluate/metrics.hpp"

#include <algorithm>
#include <string>
#include <cmath>
#include <limits>
#include <numeric>

#include "peel/errors.hpp"
#include "segment_grid.hpp"

namespace peel::evaluate {
namespace {

using detail::Segment;
using detail::SegmentTree;

constexpr double kInf = std::numeric_limits<double>::infinity();

// A ratio whose empty denominator counts as nothing to get wrong.
double ratio(std::size_t num, std::size_t den) {
    return den == 0 ? 1.0 : static_cast<double>(num) / static_cast<double>(den);
}

// The segments of an edge list.
std::vector<Segment> segments_of(std::span<const Point> points, std::span<const Edge> edges) {
    std::vector<Segment> out;
    out.reserve(edges.size());
    for (const Edge& e : edges) out.push_back({points[e.a], points[e.b], e.a, e.b});
    return out;
}

// Sum of squared distances (length-weighted), max distance and sample count
// from samples along `from` to the nearest segment of `to`: every edge is cut
// into pieces no longer than spacing, sampled at the piece ends (edge ends
// included), and integrated by the trapezoid rule.
struct Accumulated {
    double sum_sq = 0.0, length = 0.0, max = 0.0;
    std::size_t samples = 0;
};

// An edge present in both sets contributes exactly 0 (no rounding in the projection).
Accumulated accumulate(const std::vector<Segment>& from, std::span<const Edge> to_edges, const SegmentTree& to,
                       double spacing) {
    Accumulated acc;
    for (const Segment& s : from) {
        const double len = std::hypot(s.q.x - s.p.x, s.q.y - s.p.y);
        const auto pieces = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(len / spacing)));
        acc.length += len;
        acc.samples += pieces + 1;
        if (std::binary_search(to_edges.begin(), to_edges.end(), make_edge(s.a, s.b))) continue;
        const double w = len / static_cast<double>(pieces);
        double prev_sq = 0.0;
        std::uint32_t hint = SegmentTree::kNoHint;  // the previous sample's nearest segment bounds the search
        for (std::size_t k = 0; k <= pieces; ++k) {
            const double t = static_cast<double>(k) / static_cast<double>(pieces);
            const auto [d, near] = to.nearest({s.p.x + t * (s.q.x - s.p.x), s.p.y + t * (s.q.y - s.p.y)}, hint);
            hint = near;
            if (k > 0) acc.sum_sq += w * (prev_sq + d * d) / 2.0;
            prev_sq = d * d;
            acc.max = std::max(acc.max, d);
        }
    }
    return acc;
}

// One direction of the distance; infinite when `to` is empty and `from` is not.
OneSided one_sided(const Accumulated& acc) {
    return {acc.max, acc.length > 0.0 ? std::sqrt(acc.sum_sq / acc.length) : acc.max, acc.samples};
}

}  // namespace

std::vector<PointId> canonical_ids(std::span<const Point> points) {
    std::vector<PointId> order(points.size());
    std::iota(order.begin(), order.end(), PointId{0});
    std::sort(order.begin(), order.end(), [&](PointId l, PointId r) {
        return points[l] == points[r] ? l < r : lex_less(points[l], points[r]);
    });
    std::vector<PointId> canonical(points.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        canonical[order[i]] = i > 0 && points[order[i]] == points[order[i - 1]] ? canonical[order[i - 1]] : order[i];
    return canonical;
}

std::vector<Edge> normalized_edges(std::span<const Edge> edges, std::span<const PointId> canonical) {
    std::vector<Edge> out;
    out.reserve(edges.size());
    for (const Edge& e : edges) {
        const PointId a = canonical[e.a], b = canonical[e.b];
        if (a != b) out.push_back(make_edge(a, b));
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

EdgeScore score_edges(std::span<const Edge> truth, std::span<const Edge> result) {
    EdgeScore s;
    s.truth = truth.size();
    s.result = result.size();
    std::vector<Edge> common;
    std::set_intersection(truth.begin(), truth.end(), result.begin(), result.end(), std::back_inserter(common));
    s.matched = common.size();
    s.precision = ratio(s.matched, s.result);
    s.recall = ratio(s.matched, s.truth);
    s.f1 = s.precision + s.recall > 0.0 ? 2.0 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
    return s;
}

double median_edge_length(std::span<const Point> points, std::span<const Edge> edges) {
    if (edges.empty()) return 0.0;
    std::vector<double> len;
    len.reserve(edges.size());
    for (const Edge& e : edges) len.push_back(std::hypot(points[e.a].x - points[e.b].x, points[e.a].y - points[e.b].y));
    const auto mid = len.begin() + static_cast<std::ptrdiff_t>(len.size() / 2);
    std::nth_element(len.begin(), mid, len.end());
    return *mid;
}

DistanceScore score_distance(std::span<const Point> points, std::span<const Edge> truth,
                             std::span<const Edge> result, double spacing) {
    DistanceScore d;
    d.median_truth_edge = median_edge_length(points, truth);
    const double base = d.median_truth_edge > 0.0 ? d.median_truth_edge : median_edge_length(points, result);
    d.spacing = spacing > 0.0 ? spacing : base / 4.0;
    if (!(d.spacing > 0.0)) d.spacing = 1.0;  // no edges on either side: nothing to sample
    const SegmentTree truth_tree(segments_of(points, truth));
    const SegmentTree result_tree(segments_of(points, result));
    const Accumulated r2t = accumulate(result_tree.segments(), truth, truth_tree, d.spacing);
    const Accumulated t2r = accumulate(truth_tree.segments(), result, result_tree, d.spacing);
    d.result_to_truth = one_sided(r2t);
    d.truth_to_result = one_sided(t2r);
    d.hausdorff = std::max(d.result_to_truth.max, d.truth_to_result.max);
    const double length = r2t.length + t2r.length;
    d.rms = length > 0.0 ? std::sqrt((r2t.sum_sq + t2r.sum_sq) / length) : 0.0;
    if (truth.empty() != result.empty()) d.rms = kInf;
    return d;
}

Evaluation score(std::span<const Point> points, std::span<const Edge> truth, std::span<const Edge> result) {
    const std::vector<PointId> canonical = canonical_ids(points);
    const std::vector<Edge> t = normalized_edges(truth, canonical);
    const std::vector<Edge> r = normalized_edges(result, canonical);
    return {score_edges(t, r), score_distance(points, t, r), topology(points, t), topology(points, r), std::nullopt, true};
}

Evaluation score(std::span<const Point> points, std::span<const Point> clean, std::span<const Edge> truth,
                 std::span<const Point> result_points, std::span<const Edge> result,
                 std::optional<std::span<const Edge>> id_result) {
    if (clean.size() != points.size())
        throw InvalidOption("clean", std::to_string(clean.size()) + " points",
                            "not as many as the points (" + std::to_string(points.size()) + ")",
                            "the clean points are " + std::to_string(clean.size()) + ", the points " +
                                std::to_string(points.size()));
    const std::vector<Edge> t = normalized_edges(truth, canonical_ids(clean));
    const std::vector<Edge> r = normalized_edges(result, canonical_ids(result_points));
    // Both point sets in one array: clean point i is point m + i, m the result points.
    std::vector<Point> both(result_points.begin(), result_points.end());
    both.insert(both.end(), clean.begin(), clean.end());
    const auto m = static_cast<PointId>(result_points.size());
    std::vector<Edge> on_clean(t.size());
    std::transform(t.begin(), t.end(), on_clean.begin(), [m](const Edge& e) { return Edge{e.a + m, e.b + m}; });
    Evaluation e;
    if (id_result) {
        const std::vector<PointId> canonical = canonical_ids(points);
        e.edges = score_edges(normalized_edges(truth, canonical), normalized_edges(*id_result, canonical));
    }
    e.edges_scored = id_result.has_value();
    e.distance = score_distance(both, on_clean, r);
    e.truth = topology(clean, t);
    e.result = topology(result_points, r);
    RingScore rings;
    for (const Edge& edge : t)
        for (PointId v : {edge.a, edge.b})
            rings.band = std::max(rings.band, std::hypot(points[v].x - clean[v].x, points[v].y - clean[v].y));
    rings.reach = rings.band + 2.0 * median_edge_length(clean, t);
    const RingScore followed = score_rings(both, on_clean, r, rings.reach);
    rings.rings = followed.rings;
    rings.recovered = followed.recovered;
    rings.fragments = followed.fragments;
    e.rings = rings;
    return e;
}

}  // namespace peel::evaluate
