// Turning angles of curves and the edges of dropped chains.
#include "engine/curves/chains.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include <tbb/parallel_for.h>

#include "engine/peel/degree_constraint.hpp"

namespace peel {
namespace {

// |turning angle| at b between edges ab and bc. Reversing the curve negates
// the cross product exactly and keeps the dot product, so the value is the same.
double turn(const Point& a, const Point& b, const Point& c) {
    const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
    const double t = std::fabs(std::atan2(ux * vy - uy * vx, ux * vx + uy * vy));
    return std::isfinite(t) ? t : std::numbers::pi;
}

// Fixed point (2^-28 rad): an integer sum is the same in any order, and
// pi * 2^28 per vertex cannot overflow for 2^32 vertices.
constexpr double kScale = 268435456.0;

// The edge count, turning-angle sum (fixed point) and turn count of one curve.
struct Bend {
    std::size_t edges = 0, turns = 0;
    std::int64_t sum = 0;
};

// Measures curve c.
Bend bend_of(const Curves& curves, std::size_t c, std::span<const Point> points) {
    const auto ids = curves.vertices(c);
    const std::size_t n = ids.size();
    const bool closed = curves.info[c].kind == CurveKind::closed;
    Bend b;
    b.edges = closed ? n : n - 1;
    for (std::size_t i = closed ? 0 : 1; i < (closed ? n : n - 1); ++i, ++b.turns)
        b.sum += std::llround(turn(points[ids[(i + n - 1) % n]], points[ids[i]], points[ids[(i + 1) % n]]) * kScale);
    return b;
}

// Component of every curve: curves that share an end (a junction made by ϑ) are one.
std::vector<std::size_t> components(const Curves& curves) {
    std::vector<std::size_t> parent(curves.size());
    for (std::size_t c = 0; c < curves.size(); ++c) parent[c] = c;
    const auto find = [&](std::size_t c) {
        while (parent[c] != c) c = parent[c] = parent[parent[c]];
        return c;
    };
    std::vector<std::pair<PointId, std::size_t>> ends;
    for (std::size_t c = 0; c < curves.size(); ++c) {
        if (curves.info[c].kind != CurveKind::open) continue;
        const auto ids = curves.vertices(c);
        ends.emplace_back(ids.front(), c), ends.emplace_back(ids.back(), c);
    }
    std::sort(ends.begin(), ends.end());
    for (std::size_t i = 1; i < ends.size(); ++i)
        if (ends[i].first == ends[i - 1].first) parent[find(ends[i].second)] = find(ends[i - 1].second);
    for (std::size_t c = 0; c < curves.size(); ++c) parent[c] = find(c);
    return parent;
}

constexpr PointId kNoVertex = std::numeric_limits<PointId>::max();

// Up to two neighbours of a vertex and its degree (saturated at 3).
struct Neighbours {
    std::array<PointId, 2> ids{kNoVertex, kNoVertex};
    std::uint8_t degree = 0;
};

// The neighbours in `edges` of each of the sorted vertices `of`.
std::vector<Neighbours> neighbours_of(std::span<const PointId> of, std::span<const Edge> edges) {
    std::vector<Neighbours> out(of.size());
    const auto add = [&](PointId v, PointId w) {
        const auto it = std::lower_bound(of.begin(), of.end(), v);
        if (it == of.end() || *it != v) return;
        Neighbours& n = out[std::size_t(it - of.begin())];
        if (n.degree < 2) n.ids[n.degree] = w;
        n.degree = static_cast<std::uint8_t>(std::min(n.degree + 1, 3));
    };
    for (const Edge& e : edges) add(e.a, e.b), add(e.b, e.a);
    return out;
}

}  // namespace

std::vector<char> spurious_curves(const Curves& curves, std::span<const Point> points) {
    std::vector<Bend> bends(curves.size());
    tbb::parallel_for(std::size_t{0}, curves.size(), [&](std::size_t c) { bends[c] = bend_of(curves, c, points); });
    const std::vector<std::size_t> component = components(curves);
    std::vector<Bend> total(curves.size());
    for (std::size_t c = 0; c < curves.size(); ++c) {
        Bend& t = total[component[c]];
        t.edges += bends[c].edges, t.turns += bends[c].turns, t.sum += bends[c].sum;
    }
    std::vector<char> drop(curves.size(), 0);
    for (std::size_t c = 0; c < curves.size(); ++c) {
        const Bend& t = total[component[c]];
        drop[c] = t.edges + 1 < kMinChainVertices ||
                  static_cast<double>(t.sum) > kMaxMeanTurn * kScale * static_cast<double>(t.turns);
    }
    return drop;
}

std::vector<Edge> edges_without(std::span<const Edge> edges, const Curves& curves, const std::vector<char>& drop) {
    std::vector<Edge> dropped;
    for (std::size_t c = 0; c < curves.size(); ++c) {
        if (!drop[c]) continue;
        const auto ids = curves.vertices(c);
        for (std::size_t i = 0; i + 1 < ids.size(); ++i) dropped.push_back(make_edge(ids[i], ids[i + 1]));
        if (curves.info[c].kind == CurveKind::closed) dropped.push_back(make_edge(ids.back(), ids.front()));
    }
    std::sort(dropped.begin(), dropped.end());
    std::vector<Edge> kept;
    kept.reserve(edges.size() - dropped.size());
    std::set_difference(edges.begin(), edges.end(), dropped.begin(), dropped.end(), std::back_inserter(kept));
    return kept;
}

std::vector<SpurCandidate> spur_candidates(std::size_t point_count, std::span<const Edge> edges, std::size_t length) {
    const std::vector<std::uint8_t> degree = capped_degrees(point_count, edges);
    std::vector<SpurCandidate> candidates;
    for (const Edge& e : edges)
        for (PointId v : {e.a, e.b})
            if (degree[v] == 1) candidates.push_back({{v}, 1, 0});
    for (std::size_t step = 1; step <= length && !candidates.empty(); ++step) {
        std::vector<PointId> lasts;
        for (const SpurCandidate& c : candidates) lasts.push_back(c.tail[c.length - 1]);
        std::sort(lasts.begin(), lasts.end());
        lasts.erase(std::unique(lasts.begin(), lasts.end()), lasts.end());
        const std::vector<Neighbours> around = neighbours_of(lasts, edges);
        std::vector<SpurCandidate> longer;
        for (SpurCandidate c : candidates) {
            const PointId last = c.tail[c.length - 1];
            const auto at = std::lower_bound(lasts.begin(), lasts.end(), last);
            const Neighbours& n = around[std::size_t(at - lasts.begin())];
            const PointId next = c.length > 1 && n.ids[0] == c.tail[c.length - 2] ? n.ids[1] : n.ids[0];
            if (next == kNoVertex || degree[next] != 2) continue;
            if (step == length) c.hub = next;
            else c.tail[c.length++] = next;
            longer.push_back(c);
        }
        candidates = std::move(longer);
    }
    return candidates;
}

std::vector<PointId> confirmed_spurs(std::span<const Point> points, std::span<const SpurCandidate> candidates,
                                     std::span<const Edge> edges, std::span<const Edge> probe) {
    std::vector<PointId> hubs;
    for (const SpurCandidate& c : candidates) hubs.push_back(c.hub);
    std::sort(hubs.begin(), hubs.end());
    hubs.erase(std::unique(hubs.begin(), hubs.end()), hubs.end());
    const std::vector<Neighbours> before = neighbours_of(hubs, edges), after = neighbours_of(hubs, probe);
    std::vector<PointId> spurs;
    for (const SpurCandidate& c : candidates) {
        const std::size_t h = std::size_t(std::lower_bound(hubs.begin(), hubs.end(), c.hub) - hubs.begin());
        const PointId attach = c.tail[c.length - 1];
        const PointId prev = before[h].ids[0] == attach ? before[h].ids[1] : before[h].ids[0];
        const auto& now = after[h].ids;
        if (after[h].degree != 2 || (now[0] != prev && now[1] != prev)) continue;
        const PointId next = now[0] == prev ? now[1] : now[0];
        const Point& hub = points[c.hub];
        if (turn(points[prev], hub, points[next]) < turn(points[prev], hub, points[attach]))
            spurs.insert(spurs.end(), c.tail.begin(), c.tail.begin() + std::ptrdiff_t(c.length));
    }
    std::sort(spurs.begin(), spurs.end());
    spurs.erase(std::unique(spurs.begin(), spurs.end()), spurs.end());
    return spurs;
}

}  // namespace peel
