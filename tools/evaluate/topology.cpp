// Curve structure of an edge graph: chains split at vertices of degree != 2,
// nesting of the closed ones, junctions and crossings.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "peel/evaluate/metrics.hpp"
#include "segment_grid.hpp"

namespace peel::evaluate {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Adjacency in CSR form: incident edge indices per vertex.
struct Graph {
    std::vector<std::uint32_t> start;  // vertex v: incident[start[v] .. start[v+1])
    std::vector<std::uint32_t> incident;
    std::span<const Edge> edges;

    std::size_t degree(PointId v) const { return start[v + 1] - start[v]; }
    PointId other(std::uint32_t e, PointId v) const { return edges[e].a == v ? edges[e].b : edges[e].a; }
};

// Builds the adjacency of edges over n vertices.
Graph build_graph(std::size_t n, std::span<const Edge> edges) {
    Graph g{std::vector<std::uint32_t>(n + 1, 0), std::vector<std::uint32_t>(2 * edges.size()), edges};
    for (const Edge& e : edges) {
        ++g.start[e.a + 1];
        ++g.start[e.b + 1];
    }
    std::partial_sum(g.start.begin(), g.start.end(), g.start.begin());
    std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
    for (std::uint32_t i = 0; i < edges.size(); ++i) g.incident[fill[edges[i].a]++] = g.incident[fill[edges[i].b]++] = i;
    return g;
}

// An incident edge of v not yet used, or kNone.
std::uint32_t next_edge(const Graph& g, PointId v, const std::vector<bool>& used) {
    for (std::uint32_t k = g.start[v]; k < g.start[v + 1]; ++k)
        if (!used[g.incident[k]]) return g.incident[k];
    return kNone;
}

// Walks from v along edge e through degree-2 vertices; returns the vertices passed.
std::vector<PointId> walk(const Graph& g, PointId v, std::uint32_t e, std::vector<bool>& used) {
    std::vector<PointId> chain{v};
    PointId cur = v;
    while (e != kNone) {
        used[e] = true;
        cur = g.other(e, cur);
        chain.push_back(cur);
        e = g.degree(cur) == 2 ? next_edge(g, cur, used) : kNone;
    }
    return chain;
}

// Number of connected components that have an edge.
std::size_t count_components(std::size_t n, std::span<const Edge> edges) {
    std::vector<PointId> parent(n);
    std::iota(parent.begin(), parent.end(), PointId{0});
    const auto find = [&](PointId v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    std::size_t components = 0;
    std::vector<bool> touched(n, false);
    for (const Edge& e : edges) {
        components += !touched[e.a] + !touched[e.b];
        touched[e.a] = touched[e.b] = true;
        const PointId ra = find(e.a), rb = find(e.b);
        if (ra != rb) {
            parent[ra] = rb;
            --components;
        }
    }
    return components;
}

// Axis-aligned box of a polygon.
struct Box {
    double x0, y0, x1, y1;
    bool contains(const Point& p) const { return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1; }
};

Box box_of(std::span<const Point> points, const std::vector<PointId>& poly) {
    Box b{points[poly[0]].x, points[poly[0]].y, points[poly[0]].x, points[poly[0]].y};
    for (PointId v : poly) {
        b.x0 = std::min(b.x0, points[v].x);
        b.x1 = std::max(b.x1, points[v].x);
        b.y0 = std::min(b.y0, points[v].y);
        b.y1 = std::max(b.y1, points[v].y);
    }
    return b;
}

// Crossing-number test: is x inside the closed polygon?
bool inside(std::span<const Point> points, const std::vector<PointId>& poly, const Point& x) {
    bool in = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const Point& p = points[poly[i]];
        const Point& q = points[poly[j]];
        if ((p.y > x.y) != (q.y > x.y) && x.x < p.x + (x.y - p.y) * (q.x - p.x) / (q.y - p.y)) in = !in;
    }
    return in;
}

// Boxes bucketed into a uniform grid of about as many cells as boxes.
class BoxGrid {
public:
    explicit BoxGrid(const std::vector<Box>& boxes) {
        Box all = boxes.front();
        for (const Box& b : boxes)
            all = {std::min(all.x0, b.x0), std::min(all.y0, b.y0), std::max(all.x1, b.x1), std::max(all.y1, b.y1)};
        x0_ = all.x0;
        y0_ = all.y0;
        n_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::sqrt(static_cast<double>(boxes.size()))));
        cell_ = std::max({all.x1 - all.x0, all.y1 - all.y0, 1e-300}) / static_cast<double>(n_);
        std::vector<std::pair<std::size_t, std::uint32_t>> pairs;
        for (std::uint32_t k = 0; k < boxes.size(); ++k)
            for (std::size_t j = axis(boxes[k].y0, y0_); j <= axis(boxes[k].y1, y0_); ++j)
                for (std::size_t i = axis(boxes[k].x0, x0_); i <= axis(boxes[k].x1, x0_); ++i) pairs.emplace_back(j * n_ + i, k);
        std::sort(pairs.begin(), pairs.end());
        start_.assign(n_ * n_ + 1, 0);
        for (const auto& pr : pairs) ++start_[pr.first + 1];
        std::partial_sum(start_.begin(), start_.end(), start_.begin());
        for (const auto& pr : pairs) items_.push_back(pr.second);
    }

    // The boxes registered in x's cell: every box that contains x, and some others.
    std::span<const std::uint32_t> candidates(const Point& x) const {
        const std::size_t c = axis(x.y, y0_) * n_ + axis(x.x, x0_);
        return {items_.data() + start_[c], start_[c + 1] - start_[c]};
    }

private:
    std::size_t axis(double v, double origin) const {
        const double k = std::floor((v - origin) / cell_);
        return k > 0.0 ? std::min(static_cast<std::size_t>(k), n_ - 1) : 0;
    }
    double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
    std::size_t n_ = 1;
    std::vector<std::size_t> start_;
    std::vector<std::uint32_t> items_;
};

// Closed curves inside an odd number of others; each is probed at the midpoint of its first edge.
std::size_t count_holes(std::span<const Point> points, const std::vector<std::vector<PointId>>& closed) {
    if (closed.empty()) return 0;
    std::vector<Box> boxes;
    for (const auto& poly : closed) boxes.push_back(box_of(points, poly));
    const BoxGrid grid(boxes);
    std::size_t holes = 0;
    for (std::size_t i = 0; i < closed.size(); ++i) {
        const Point& p = points[closed[i][0]];
        const Point& q = points[closed[i][1]];
        const Point probe{(p.x + q.x) / 2.0, (p.y + q.y) / 2.0};
        std::size_t depth = 0;
        for (std::uint32_t j : grid.candidates(probe))
            if (j != i && boxes[j].contains(probe) && inside(points, closed[j], probe)) ++depth;
        holes += depth % 2;
    }
    return holes;
}

// Pairs of edges crossing properly.
std::size_t count_crossings(std::span<const Point> points, std::span<const Edge> edges) {
    std::vector<detail::Segment> segs;
    for (const Edge& e : edges) segs.push_back({points[e.a], points[e.b], e.a, e.b});
    const detail::SegmentGrid grid(std::move(segs), median_edge_length(points, edges));
    std::size_t crossings = 0;
    for (const auto& [i, j] : grid.candidate_pairs())
        crossings += detail::properly_cross(grid.segments()[i], grid.segments()[j]);
    return crossings;
}

}  // namespace

std::vector<Chain> chains(std::size_t point_count, std::span<const Edge> edges) {
    const Graph g = build_graph(point_count, edges);
    std::vector<bool> used(edges.size(), false);
    std::vector<Chain> out;
    const auto record = [&](std::vector<PointId> chain) {
        const bool closed = chain.front() == chain.back();
        if (closed) chain.pop_back();
        out.push_back(Chain{std::move(chain), closed});
    };
    for (PointId v = 0; v < point_count; ++v) {
        if (g.degree(v) == 2) continue;
        for (std::uint32_t e = next_edge(g, v, used); e != kNone; e = next_edge(g, v, used)) record(walk(g, v, e, used));
    }
    for (std::uint32_t e = 0; e < edges.size(); ++e)  // what is left are cycles of degree-2 vertices
        if (!used[e]) record(walk(g, edges[e].a, e, used));
    return out;
}

Topology topology(std::span<const Point> points, std::span<const Edge> edges) {
    Topology t;
    const Graph g = build_graph(points.size(), edges);
    for (PointId v = 0; v < points.size(); ++v) t.junctions += g.degree(v) >= 3;
    std::vector<std::vector<PointId>> closed;
    for (Chain& chain : chains(points.size(), edges)) {
        if (chain.closed) closed.push_back(std::move(chain.ids));
        else ++t.open;
    }
    t.closed = closed.size();
    t.components = count_components(points.size(), edges);
    t.holes = count_holes(points, closed);
    t.crossings = count_crossings(points, edges);
    return t;
}

}  // namespace peel::evaluate
