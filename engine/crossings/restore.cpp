// Curve ends, their proposals, and the automatic ϑ from facing ends.
#include "engine/crossings/restore.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "engine/curves/chains.hpp"
#include "engine/noise/point_index.hpp"
#include "engine/prune/degree_constraint.hpp"
#include "engine/geometry/edge_order.hpp"

namespace peel::detail {
namespace {

// An end takes part in the automatic ϑ when, within this many of its own edge
// lengths and inside this cone around the direction its curve runs out, it
// meets another end that faces it back, or its own proposal.
constexpr double kFacingReach = 3.0;
constexpr double kFacingCosine = 0.5;  // 60 degrees
constexpr double kMaxAutomaticTheta = kFacingReach;

// True when `to` lies in the cone ahead of the end (the ray neighbour -> at).
bool ahead_of(std::span<const Point> points, const CurveEnd& end, const Point& to) {
    const Point& p = points[end.at];
    const Point& q = points[end.neighbor];
    const double dx = p.x - q.x, dy = p.y - q.y, tx = to.x - p.x, ty = to.y - p.y;
    const double dot = dx * tx + dy * ty;
    const double norms = std::sqrt((dx * dx + dy * dy) * (tx * tx + ty * ty));
    return dot > kFacingCosine * norms;
}

// The ϑ that accepts end's proposal exactly: just above |pk| / |e|.
double theta_needed(std::span<const Point> points, const CurveEnd& end) {
    const double ratio = std::sqrt(squared_length(points[end.at], points[end.proposal]) /
                                   squared_length(points[end.at], points[end.neighbor]));
    double theta = ratio;
    while (!proposal_accepted(points, end, theta)) theta = std::nextafter(theta, 2 * theta + 1);
    return theta;
}

// The pieces of a graph of degree at most 2 (paths and cycles): every
// vertex's piece, and whether the chain filter keeps the piece.
struct Pieces {
    std::vector<std::uint32_t> of;  // piece of every vertex
    std::vector<std::uint8_t> real;  // by piece
};

// Walks each piece once: paths from an end first, then the cycles left.
Pieces pieces_of(std::span<const Point> points, std::span<const Edge> edges) {
    const std::size_t n = points.size();
    const NeighbourTable table = neighbour_table(n, edges);
    constexpr std::uint32_t unseen = 0xffffffffu;
    Pieces pieces{std::vector<std::uint32_t>(n, unseen), {}};
    std::vector<PointId> walked;
    const auto walk = [&](PointId start, bool closed) {
        walked.clear();
        const auto id = static_cast<std::uint32_t>(pieces.real.size());
        for (PointId at = start, from = kNoVertex; at != kNoVertex && pieces.of[at] == unseen;) {
            pieces.of[at] = id;
            walked.push_back(at);
            const std::array<PointId, 2>& next = table[at].ids;
            from = std::exchange(at, next[0] != from ? next[0] : next[1]);
        }
        pieces.real.push_back(!spurious_path(points, walked, closed));
    };
    for (PointId p = 0; p < n; ++p)
        if (pieces.of[p] == unseen && table[p].degree < 2) walk(p, false);
    for (PointId p = 0; p < n; ++p)
        if (pieces.of[p] == unseen) walk(p, true);
    return pieces;
}

}  // namespace

std::vector<CurveEnd> ends_of_real_curves(std::span<const Point> points, std::span<const Edge> edges,
                                          std::span<const CurveEnd> ends) {
    const Pieces pieces = pieces_of(points, edges);
    const auto proposes_to_real = [&](const CurveEnd& end) {
        return end.proposal != ShortestTwo::kNone && pieces.real[pieces.of[end.proposal]];
    };
    // A short piece bridges when both of its ends propose to real pieces, or
    // when two ends of real pieces propose to it (a tiny cycle at a crossing).
    std::vector<std::uint32_t> ends_to_real(pieces.real.size(), 0), real_ends_in(pieces.real.size(), 0);
    for (const CurveEnd& end : ends) {
        ends_to_real[pieces.of[end.at]] += proposes_to_real(end);
        if (end.proposal != ShortestTwo::kNone && pieces.real[pieces.of[end.at]]) ++real_ends_in[pieces.of[end.proposal]];
    }
    const auto usable = [&](PointId v) {
        const std::uint32_t piece = pieces.of[v];
        return pieces.real[piece] || ends_to_real[piece] == 2 || real_ends_in[piece] >= 2;
    };
    std::vector<CurveEnd> kept;
    for (const CurveEnd& end : ends)
        if (end.proposal != ShortestTwo::kNone && usable(end.at) && usable(end.proposal)) kept.push_back(end);
    return kept;
}

std::vector<CurveEnd> curve_ends(std::size_t point_count, std::span<const Edge> edges, const StarSummary& summary) {
    const std::vector<std::uint8_t> degree = capped_degrees(point_count, edges);
    std::vector<PointId> neighbor(point_count, ShortestTwo::kNone);
    for (const Edge& e : edges) {
        neighbor[e.a] = e.b;
        neighbor[e.b] = e.a;
    }
    std::vector<CurveEnd> ends;
    for (PointId p = 0; p < point_count; ++p) {
        if (degree[p] != 1) continue;
        const PointId k = summary.nearest[p] != neighbor[p] ? summary.nearest[p] : summary.second[p];
        ends.push_back(CurveEnd{p, neighbor[p], k});
    }
    return ends;
}

bool proposal_accepted(std::span<const Point> points, const CurveEnd& end, double theta) {
    if (end.proposal == ShortestTwo::kNone) return false;
    return squared_length(points[end.at], points[end.proposal]) <
           theta * theta * squared_length(points[end.at], points[end.neighbor]);
}

std::vector<Edge> restore_crossings(std::span<const Point> points, std::span<const Edge> edges,
                                    std::span<const CurveEnd> ends, double theta, std::size_t& added) {
    std::vector<Edge> proposals;
    for (const CurveEnd& end : ends)
        if (proposal_accepted(points, end, theta)) proposals.push_back(make_edge(end.at, end.proposal));
    std::sort(proposals.begin(), proposals.end());
    proposals.erase(std::unique(proposals.begin(), proposals.end()), proposals.end());
    added = proposals.size();
    // A proposal never repeats an edge: k is not adjacent to p, and p has only one edge.
    std::vector<Edge> merged(edges.size() + proposals.size());
    std::merge(edges.begin(), edges.end(), proposals.begin(), proposals.end(), merged.begin());
    return merged;
}

double automatic_theta(std::span<const Point> points, std::span<const CurveEnd> ends) {
    std::vector<Point> at(ends.size());
    for (std::size_t i = 0; i < ends.size(); ++i) at[i] = points[ends[i].at];
    const PointIndex index(std::move(at));
    double theta = 0.0;
    std::vector<std::uint32_t> near;
    for (const CurveEnd& end : ends) {
        if (end.proposal == ShortestTwo::kNone) continue;
        const double edge2 = squared_length(points[end.at], points[end.neighbor]);
        if (!(edge2 > 0.0) || !std::isfinite(edge2)) continue;  // lengths lost to under- or overflow
        const double reach2 = kFacingReach * kFacingReach * edge2;
        near.clear();
        index.within(points[end.at], reach2, near);
        const bool faces_an_end = std::any_of(near.begin(), near.end(), [&](std::uint32_t j) {
            const CurveEnd& other = ends[j];
            return other.at != end.at && ahead_of(points, end, points[other.at]) &&
                   ahead_of(points, other, points[end.at]);
        });
        const bool runs_into_proposal = ahead_of(points, end, points[end.proposal]) &&
                                        squared_length(points[end.at], points[end.proposal]) <= reach2;
        if (faces_an_end || runs_into_proposal)
            theta = std::max(theta, std::min(kMaxAutomaticTheta, theta_needed(points, end)));
    }
    return theta;
}

DegreeCounts count_degrees(std::size_t point_count, std::span<const Edge> edges) {
    const std::vector<std::uint8_t> degree = capped_degrees(point_count, edges);
    DegreeCounts counts;
    counts.ends = static_cast<std::size_t>(std::count(degree.begin(), degree.end(), std::uint8_t{1}));
    counts.junctions = static_cast<std::size_t>(std::count(degree.begin(), degree.end(), std::uint8_t{3}));
    return counts;
}

}  // namespace peel::detail
