// Turning angles of curves and the edges of dropped chains.
#include "engine/curves/chains.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include <tbb/parallel_for.h>

#include "engine/geometry/edge_order.hpp"

namespace peel::detail {
namespace {

// Turning angle at b between edges ab and bc, counter-clockwise positive (NaN
// when the products overflow). Reversing the curve negates the cross product
// exactly and keeps the dot product, so only the sign changes.
double signed_turn(const Point& a, const Point& b, const Point& c) {
    const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
    return std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
}

// |turning angle| at b between edges ab and bc (pi when it overflows).
double turn(const Point& a, const Point& b, const Point& c) {
    const double t = std::fabs(signed_turn(a, b, c));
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

// Measures the path (closed: the cycle) through ids.
Bend bend_of(std::span<const PointId> ids, bool closed, std::span<const Point> points) {
    const std::size_t n = ids.size();
    Bend b;
    b.edges = closed ? n : n - 1;
    for (std::size_t i = closed ? 0 : 1; i < (closed ? n : n - 1); ++i, ++b.turns)
        b.sum += std::llround(turn(points[ids[(i + n - 1) % n]], points[ids[i]], points[ids[(i + 1) % n]]) * kScale);
    return b;
}

// Measures curve c.
Bend bend_of(const Curves& curves, std::size_t c, std::span<const Point> points) {
    return bend_of(curves.vertices(c), curves.info[c].kind == CurveKind::closed, points);
}

// True when a curve (or a component of curves) of this bend is dropped.
bool spurious(const Bend& t) {
    return t.edges + 1 < kMinChainVertices ||
           static_cast<double>(t.sum) > kMaxMeanTurn * kScale * static_cast<double>(t.turns);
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
        ends.emplace_back(ids.front(), c);
        ends.emplace_back(ids.back(), c);
    }
    std::sort(ends.begin(), ends.end());
    for (std::size_t i = 1; i < ends.size(); ++i)
        if (ends[i].first == ends[i - 1].first) parent[find(ends[i].second)] = find(ends[i - 1].second);
    for (std::size_t c = 0; c < curves.size(); ++c) parent[c] = find(c);
    return parent;
}

// The neighbour of v (degree 2) that is not `from`.
PointId other_neighbour(const Neighbours& v, PointId from) { return v.ids[0] == from ? v.ids[1] : v.ids[0]; }

// True when the path (a tail and its hub) would pass the chain filter as a
// curve of its own: kMinChainVertices vertices or more besides the hub that
// turn kMaxMeanTurn or less on average (a curve sampled coarser, not outliers).
bool smooth_curve(std::span<const Point> points, std::span<const PointId> path) {
    if (path.size() < kMinChainVertices + 1) return false;
    double sum = 0.0;
    for (std::size_t i = 1; i + 1 < path.size(); ++i) sum += turn(points[path[i - 1]], points[path[i]], points[path[i + 1]]);
    return sum <= kMaxMeanTurn * double(path.size() - 2);
}

// A detour candidate with its turning gain; gain is NaN when o is no candidate.
struct Detour {
    DetourCandidate at;
    double gain = std::numeric_limits<double>::quiet_NaN();
};

// Tests vertex o of `table` against the detour pattern (chains.hpp).
Detour detour_at(std::span<const Point> points, const NeighbourTable& table, PointId o) {
    Detour d;
    const auto two = [&](PointId v) { return table[v].degree == 2; };
    if (!two(o)) return d;
    const PointId a = table[o].ids[0], b = table[o].ids[1];
    if (!two(a) || !two(b)) return d;
    const PointId p = other_neighbour(table[a], o), q = other_neighbour(table[b], o);
    if (!two(p) || !two(q)) return d;
    std::array<PointId, 7> seven{other_neighbour(table[p], a), p, a, o, b, q, other_neighbour(table[q], b)};
    const auto at = [&](std::size_t i) -> const Point& { return points[seven[i]]; };
    const double ta = signed_turn(at(1), at(2), at(3)), to = signed_turn(at(2), at(3), at(4)),
                 tb = signed_turn(at(3), at(4), at(5));
    const double na = signed_turn(at(1), at(2), at(4)), nb = signed_turn(at(2), at(4), at(5));
    const double smooth = std::max({std::fabs(signed_turn(at(0), at(1), at(2))), std::fabs(na), std::fabs(nb),
                                    std::fabs(signed_turn(at(4), at(5), at(6)))});
    const double gain = std::fabs(ta) + std::fabs(to) + std::fabs(tb) - std::fabs(na) - std::fabs(nb);
    std::sort(seven.begin(), seven.end());
    if (std::adjacent_find(seven.begin(), seven.end()) != seven.end()) return d;
    if (ta * to < 0.0 && tb * to < 0.0 && smooth < kMaxSmoothTurn && gain >= kMinDetourGain)
        d = {{o, a, b, p, q}, gain};  // NaN anywhere fails a comparison and leaves d empty
    return d;
}

}  // namespace

NeighbourTable neighbour_table(std::size_t point_count, std::span<const Edge> edges) {
    NeighbourTable out(point_count);
    const auto add = [&](PointId v, PointId w) {
        Neighbours& n = out[v];
        if (n.degree < 2) n.ids[n.degree] = w;
        n.degree = static_cast<std::uint8_t>(std::min(n.degree + 1, 3));
    };
    for (const Edge& e : edges) {
        add(e.a, e.b);
        add(e.b, e.a);
    }
    return out;
}

std::vector<char> spurious_curves(const Curves& curves, std::span<const Point> points) {
    std::vector<Bend> bends(curves.size());
    tbb::parallel_for(std::size_t{0}, curves.size(), [&](std::size_t c) { bends[c] = bend_of(curves, c, points); });
    const std::vector<std::size_t> component = components(curves);
    std::vector<Bend> total(curves.size());
    for (std::size_t c = 0; c < curves.size(); ++c) {
        Bend& t = total[component[c]];
        t.edges += bends[c].edges;
        t.turns += bends[c].turns;
        t.sum += bends[c].sum;
    }
    std::vector<char> drop(curves.size(), 0);
    for (std::size_t c = 0; c < curves.size(); ++c) {
        drop[c] = spurious(total[component[c]]);
    }
    return drop;
}

double outlier_edge_ratio(const Curves& curves, std::span<const Point> points, const std::vector<char>& drop) {
    std::vector<double> dropped, kept;  // squared edge lengths
    for (std::size_t c = 0; c < curves.size(); ++c) {
        const auto ids = curves.vertices(c);
        std::vector<double>& to = drop[c] ? dropped : kept;
        for (std::size_t i = 0; i + 1 < ids.size(); ++i) to.push_back(squared_length(points[ids[i]], points[ids[i + 1]]));
        if (curves.info[c].kind == CurveKind::closed && ids.size() > 2)
            to.push_back(squared_length(points[ids.back()], points[ids.front()]));
    }
    if (dropped.empty() || kept.empty()) return 0.0;
    const auto median = [](std::vector<double>& v) {
        const auto middle = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
        std::nth_element(v.begin(), middle, v.end());
        return *middle;
    };
    const double kept_median = median(kept);
    return kept_median > 0.0 ? std::sqrt(median(dropped) / kept_median) : 0.0;
}

bool spurious_path(std::span<const Point> points, std::span<const PointId> ids, bool closed) {
    return ids.size() < 2 || spurious(bend_of(ids, closed, points));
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

std::vector<Edge> edges_without_jumps(std::span<const Point> points, std::span<const Edge> edges, double ratio) {
    // The two longest squared lengths at every vertex (0: none).
    std::vector<std::array<double, 2>> longest(points.size(), {0.0, 0.0});
    const auto squared = [&](const Edge& e) {
        const double dx = points[e.a].x - points[e.b].x, dy = points[e.a].y - points[e.b].y;
        return dx * dx + dy * dy;
    };
    for (const Edge& e : edges)
        for (PointId v : {e.a, e.b}) {
            auto& l = longest[v];
            const double s = squared(e);
            if (s > l[0]) {
                l[1] = l[0];
                l[0] = s;
            } else if (s > l[1]) {
                l[1] = s;
            }
        }
    // The longest other edge at v: the second longest when e is the longest (equal ones share the place).
    const auto other = [&](PointId v, double s) { return longest[v][0] == s ? longest[v][1] : longest[v][0]; };
    const double r2 = ratio * ratio;
    std::vector<Edge> kept;
    kept.reserve(edges.size());
    for (const Edge& e : edges) {
        const double s = squared(e), beside = std::max(other(e.a, s), other(e.b, s));
        if (!(beside > 0.0 && s > r2 * beside)) kept.push_back(e);
    }
    return kept;
}

std::vector<SpurCandidate> spur_candidates(const NeighbourTable& table, std::size_t length) {
    std::vector<SpurCandidate> candidates;
    for (std::size_t end = 0; end < table.size(); ++end) {
        if (table[end].degree != 1) continue;
        SpurCandidate c{{static_cast<PointId>(end)}, table[end].ids[0]};
        while (table[c.hub].degree == 2 && c.tail.size() < length) {
            c.tail.push_back(c.hub);
            c.hub = other_neighbour(table[c.hub], c.tail[c.tail.size() - 2]);
        }
        if (c.tail.size() == length && table[c.hub].degree == 2) candidates.push_back(std::move(c));
    }
    return candidates;
}

std::vector<SpurCandidate> long_tail_candidates(std::span<const Point> points, const NeighbourTable& table) {
    const auto length = [&](PointId u, PointId v) { return std::hypot(points[u].x - points[v].x, points[u].y - points[v].y); };
    std::vector<SpurCandidate> candidates;
    for (std::size_t end = 0; end < points.size(); ++end) {
        if (table[end].degree != 1) continue;
        // path[i] is the i-th vertex from the end; run the summed length of the edges before the last two.
        std::vector<PointId> path{static_cast<PointId>(end), table[end].ids[0]};
        double run = 0.0;
        while (path.size() < kMaxLongTail + 2 && table[path.back()].degree == 2) {
            path.push_back(other_neighbour(table[path.back()], path[path.size() - 2]));
            const std::size_t n = path.size();
            const double attach = length(path[n - 3], path[n - 2]), beyond = length(path[n - 2], path[n - 1]);
            if (n >= 4 && std::max(attach, beyond) * kLongTailRatio * double(n - 3) < run) {
                if (!smooth_curve(points, {path.begin(), path.end() - 1}))
                    candidates.push_back({{path.begin(), path.end() - 2}, path[n - 2]});
                break;
            }
            run += attach;
        }
    }
    return candidates;
}

std::vector<PointId> long_edge_runs(std::span<const SpurCandidate> long_tails) {
    std::vector<PointId> out;
    for (const SpurCandidate& c : long_tails) out.insert(out.end(), c.tail.begin(), c.tail.end() - 1);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

std::vector<PointId> confirmed_spurs(std::span<const Point> points, std::span<const SpurCandidate> candidates,
                                     const NeighbourTable& before, const NeighbourTable& probe) {
    std::vector<PointId> spurs;
    for (const SpurCandidate& c : candidates) {
        const PointId attach = c.tail.back();
        const PointId prev = other_neighbour(before[c.hub], attach);
        const Neighbours& now = probe[c.hub];
        if (now.degree != 2 || (now.ids[0] != prev && now.ids[1] != prev)) continue;
        const PointId next = other_neighbour(now, prev);
        const Point& hub = points[c.hub];
        if (turn(points[prev], hub, points[next]) < turn(points[prev], hub, points[attach]))
            spurs.insert(spurs.end(), c.tail.begin(), c.tail.end());
    }
    std::sort(spurs.begin(), spurs.end());
    spurs.erase(std::unique(spurs.begin(), spurs.end()), spurs.end());
    return spurs;
}

std::vector<DetourCandidate> detour_candidates(std::span<const Point> points, const NeighbourTable& table) {
    std::vector<Detour> detours(points.size());
    tbb::parallel_for(std::size_t{0}, points.size(), [&](std::size_t v) {
        detours[v] = detour_at(points, table, static_cast<PointId>(v));
    });
    // o beats a neighbouring candidate n when it gains more, or as much with the smaller id.
    const auto beats = [&](PointId o, PointId n) {
        const double g = detours[n].gain;
        return std::isnan(g) || detours[o].gain > g || (detours[o].gain == g && o < n);
    };
    std::vector<DetourCandidate> out;
    for (std::size_t v = 0; v < points.size(); ++v) {
        const Detour& d = detours[v];
        if (!std::isnan(d.gain) && beats(d.at.vertex, d.at.a) && beats(d.at.vertex, d.at.b)) out.push_back(d.at);
    }
    return out;
}

std::vector<PointId> confirmed_detours(std::span<const DetourCandidate> candidates, const NeighbourTable& probe) {
    const auto joins = [&](PointId v, PointId x, PointId y) {
        const Neighbours& n = probe[v];
        return n.degree == 2 && ((n.ids[0] == x && n.ids[1] == y) || (n.ids[0] == y && n.ids[1] == x));
    };
    std::vector<PointId> out;
    for (const DetourCandidate& c : candidates)
        if (joins(c.a, c.p, c.b) && joins(c.b, c.a, c.q)) out.push_back(c.vertex);
    return out;
}

}  // namespace peel::detail
