// Faces of the final edge graph by walking its half-edges.
//
// Around each vertex the half-edges are sorted counter-clockwise; the walk
// leaves u->v by v->w, w the neighbour after u clockwise around v, so each
// closed walk has its face on the left. A walk that repeats a vertex is split
// there into simple rings: counter-clockwise, a face's outer ring;
// clockwise, a hole in a face; two vertices, a spike or bridge walked both
// ways (dropped). A walk with no counter-clockwise ring is the outside of a
// piece of the graph: the face it lies in is found by shooting a ray down
// from its lex-smallest vertex, as nest_closed_curves does. All tests are
// exact (orientation and coordinate comparisons).
#include "engine/curves/faces.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>

#include "engine/curves/columns.hpp"
#include "engine/geometry/orientation.hpp"

namespace peel::detail {
namespace {

constexpr std::uint32_t kNoCycle = ~std::uint32_t{0};

// The half-edges of the graph: slot s of vertex owner[s]'s list goes to to[s];
// each list sorted counter-clockwise by direction, starting at direction +x.
struct HalfEdges {
    std::vector<std::uint32_t> offset;
    std::vector<PointId> owner, to;
    std::vector<std::uint32_t> twin;

    HalfEdges(std::span<const Point> points, std::span<const Edge> edges) : offset(points.size() + 1, 0) {
        for (const Edge& e : edges) {
            ++offset[e.a + 1];
            ++offset[e.b + 1];
        }
        std::partial_sum(offset.begin(), offset.end(), offset.begin());
        owner.resize(edges.size() * 2);
        to.resize(edges.size() * 2);
        std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
        for (const Edge& e : edges) {
            owner[fill[e.a]] = e.a;
            to[fill[e.a]++] = e.b;
            owner[fill[e.b]] = e.b;
            to[fill[e.b]++] = e.a;
        }
        for (PointId v = 0; v < points.size(); ++v) sort_around(points, v);
        twin.resize(to.size());
        for (std::uint32_t s = 0; s < to.size(); ++s) twin[s] = slot(to[s], owner[s]);
    }

    std::uint32_t degree(PointId v) const { return offset[v + 1] - offset[v]; }

    // The slot of u's list that goes to v.
    std::uint32_t slot(PointId u, PointId v) const {
        std::uint32_t s = offset[u];
        while (to[s] != v) ++s;
        return s;
    }

    // The half-edge the walk takes after s.
    std::uint32_t next(std::uint32_t s) const {
        const std::uint32_t t = twin[s];
        const PointId v = owner[t];
        return t == offset[v] ? offset[v + 1] - 1 : t - 1;
    }

private:
    // Sorts v's neighbours counter-clockwise: the upper half-plane (angles in [0, pi)) first.
    void sort_around(std::span<const Point> points, PointId v) {
        const Point& c = points[v];
        const auto upper = [&](PointId p) { return points[p].y > c.y || (points[p].y == c.y && points[p].x > c.x); };
        std::sort(to.begin() + offset[v], to.begin() + offset[v + 1], [&](PointId a, PointId b) {
            if (upper(a) != upper(b)) return upper(a);
            return orientation(c, points[a], points[b]) > 0;
        });
    }
};

// One closed walk: its simple rings, and whether one of them is a face's outer ring.
struct Walk {
    std::vector<std::vector<PointId>> rings;  // the counter-clockwise one (if any) first
    PointId lowest = 0;                       // lex-smallest vertex of the walk
    bool bounded = false;
};

// Rotates a ring to start at its lex-smallest vertex.
void start_at_lowest(std::vector<PointId>& ring, std::span<const Point> points) {
    const auto lowest = std::min_element(ring.begin(), ring.end(),
                                         [&](PointId p, PointId q) { return lex_less(points[p], points[q]); });
    std::rotate(ring.begin(), lowest, ring.end());
}

// True when a ring that starts at its lex-smallest vertex runs counter-clockwise.
bool ring_ccw(const std::vector<PointId>& ring, std::span<const Point> points) {
    return orientation(points[ring.back()], points[ring[0]], points[ring[1]]) > 0;
}

// Splits the closed walk at its repeated vertices into rings of 3 vertices or
// more; on_stack (all -1 on entry and exit) marks the vertices being walked.
std::vector<std::vector<PointId>> split_walk(std::span<const PointId> walk, std::vector<std::int32_t>& on_stack) {
    std::vector<std::vector<PointId>> rings;
    std::vector<PointId> stack;
    for (const PointId v : walk) {
        if (on_stack[v] < 0) {
            on_stack[v] = static_cast<std::int32_t>(stack.size());
            stack.push_back(v);
            continue;
        }
        const std::size_t at = static_cast<std::size_t>(on_stack[v]);
        if (stack.size() - at >= 3) rings.emplace_back(stack.begin() + std::ptrdiff_t(at), stack.end());
        for (std::size_t k = at + 1; k < stack.size(); ++k) on_stack[stack[k]] = -1;
        stack.resize(at + 1);
    }
    if (stack.size() >= 3) rings.push_back(stack);
    for (const PointId v : stack) on_stack[v] = -1;
    return rings;
}

// Every closed walk of the half-edges; cycle_of[s]: the walk slot s is on.
std::vector<Walk> walks_of(const HalfEdges& half, std::span<const Point> points, std::vector<std::uint32_t>& cycle_of) {
    std::vector<Walk> walks;
    std::vector<std::int32_t> on_stack(points.size(), -1);
    std::vector<PointId> vertices;
    cycle_of.assign(half.to.size(), kNoCycle);
    for (std::uint32_t first = 0; first < half.to.size(); ++first) {
        if (cycle_of[first] != kNoCycle) continue;
        vertices.clear();
        for (std::uint32_t s = first; cycle_of[s] == kNoCycle; s = half.next(s)) {
            cycle_of[s] = static_cast<std::uint32_t>(walks.size());
            vertices.push_back(half.owner[s]);
        }
        Walk walk;
        walk.lowest = *std::min_element(vertices.begin(), vertices.end(),
                                        [&](PointId p, PointId q) { return lex_less(points[p], points[q]); });
        walk.rings = split_walk(vertices, on_stack);
        for (std::vector<PointId>& ring : walk.rings) start_at_lowest(ring, points);
        const auto shell = std::find_if(walk.rings.begin(), walk.rings.end(),
                                        [&](const std::vector<PointId>& ring) { return ring_ccw(ring, points); });
        walk.bounded = shell != walk.rings.end();
        if (walk.bounded) std::iter_swap(walk.rings.begin(), shell);
        walks.push_back(std::move(walk));
    }
    return walks;
}

// For every walk that bounds no face, the bounded walk of the face it lies
// in, or kNoCycle (the unbounded face): the face above the edge directly
// below its lex-smallest vertex, or the face that edge's own outside lies in.
std::vector<std::uint32_t> enclosing_walks(std::span<const Point> points, std::span<const Edge> edges,
                                           const HalfEdges& half, const std::vector<std::uint32_t>& cycle_of,
                                           const std::vector<Walk>& walks) {
    const auto lo = [&](const Edge& e) { return lex_less(points[e.a], points[e.b]) ? e.a : e.b; };
    const auto hi = [&](const Edge& e) { return lex_less(points[e.a], points[e.b]) ? e.b : e.a; };
    std::vector<std::uint32_t> outside;
    for (std::uint32_t w = 0; w < walks.size(); ++w)
        if (!walks[w].bounded) outside.push_back(w);
    std::sort(outside.begin(), outside.end(), [&](std::uint32_t l, std::uint32_t r) {
        return lex_less(points[walks[l].lowest], points[walks[r].lowest]);
    });
    const auto ends = [&](std::size_t i) {
        return std::pair<const Point&, const Point&>{points[lo(edges[i])], points[hi(edges[i])]};
    };
    const EdgeColumns columns(edges.size(), ends, outside.size());
    std::vector<std::uint32_t> enclosing(walks.size(), kNoCycle);
    // In (x, y) order of the lowest vertices: the walk of the edge below starts earlier.
    for (const std::uint32_t w : outside) {
        const std::uint32_t e = columns.below(points[walks[w].lowest]);
        if (e == kNoEdge) continue;
        const std::uint32_t above = cycle_of[half.slot(lo(edges[e]), hi(edges[e]))];
        enclosing[w] = walks[above].bounded ? above : enclosing[above];
    }
    return enclosing;
}

// Lexicographic comparison of two rings' coordinate sequences.
bool ring_less(const std::vector<PointId>& a, const std::vector<PointId>& b, std::span<const Point> points) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(),
                                        [&](PointId p, PointId q) { return lex_less(points[p], points[q]); });
}

// The component of every curve vertex.
std::vector<std::size_t> vertex_components(std::size_t point_count, const Curves& curves) {
    std::vector<std::size_t> component(point_count, 0);
    for (std::size_t c = 0; c < curves.size(); ++c)
        for (const PointId v : curves.vertices(c)) component[v] = curves.info[c].component;
    return component;
}

// The edges of the curves: consecutive vertices, and a closed curve's last and first.
std::vector<Edge> curve_edges(const Curves& curves) {
    std::vector<Edge> edges;
    for (std::size_t c = 0; c < curves.size(); ++c) {
        const auto ids = curves.vertices(c);
        for (std::size_t i = 0; i + 1 < ids.size(); ++i) edges.push_back(Edge{ids[i], ids[i + 1]});
        if (curves.info[c].kind == CurveKind::closed && ids.size() > 2) edges.push_back(Edge{ids.back(), ids.front()});
    }
    return edges;
}

}  // namespace

std::vector<PointId> junctions_of(const Curves& curves) {
    std::vector<PointId> ends;
    for (std::size_t c = 0; c < curves.size(); ++c)
        if (curves.info[c].kind == CurveKind::open) {
            ends.push_back(curves.vertices(c).front());
            ends.push_back(curves.vertices(c).back());
        }
    std::sort(ends.begin(), ends.end());
    std::vector<PointId> junctions;
    for (std::size_t k = 0; k + 2 < ends.size(); ++k)
        if (ends[k] == ends[k + 2] && (junctions.empty() || junctions.back() != ends[k])) junctions.push_back(ends[k]);
    return junctions;
}

std::vector<Face> junction_faces(std::span<const Point> points, const Curves& curves) {
    const std::vector<Edge> edges = curve_edges(curves);
    const HalfEdges half(points, edges);
    const auto junction = [&](PointId v) { return half.degree(v) >= 3; };
    std::vector<std::uint32_t> cycle_of;
    std::vector<Walk> walks = walks_of(half, points, cycle_of);
    const std::vector<std::uint32_t> enclosing = enclosing_walks(points, edges, half, cycle_of, walks);
    std::vector<std::uint32_t> face_of_walk(walks.size(), kNoCycle);
    std::vector<Face> faces;
    for (std::uint32_t w = 0; w < walks.size(); ++w) {
        if (!walks[w].bounded) continue;
        const std::vector<PointId>& shell = walks[w].rings.front();
        if (std::none_of(shell.begin(), shell.end(), junction)) continue;  // a closed curve: already a polygon
        face_of_walk[w] = static_cast<std::uint32_t>(faces.size());
        Face& face = faces.emplace_back();
        face.shell = shell;
        face.holes.assign(walks[w].rings.begin() + 1, walks[w].rings.end());
    }
    for (std::uint32_t w = 0; w < walks.size(); ++w) {
        if (walks[w].bounded || enclosing[w] == kNoCycle || face_of_walk[enclosing[w]] == kNoCycle) continue;
        std::vector<std::vector<PointId>>& holes = faces[face_of_walk[enclosing[w]]].holes;
        holes.insert(holes.end(), walks[w].rings.begin(), walks[w].rings.end());
    }
    const std::vector<std::size_t> component = vertex_components(points.size(), curves);
    for (Face& face : faces) {
        face.component = component[face.shell[0]];
        std::sort(face.holes.begin(), face.holes.end(),
                  [&](const auto& a, const auto& b) { return ring_less(a, b, points); });
    }
    std::sort(faces.begin(), faces.end(), [&](const Face& a, const Face& b) { return ring_less(a.shell, b.shell, points); });
    return faces;
}

}  // namespace peel::detail
