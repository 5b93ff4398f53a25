// Basic value types shared by every stage of peel.
#pragma once

#include <cstdint>
#include <vector>

namespace peel {

// Index of a point in the input (0-based position); also the vertex id.
using PointId = std::uint32_t;

// A planar input sample.
struct Point {
    double x = 0.0;
    double y = 0.0;
    friend bool operator==(const Point&, const Point&) = default;
};

// An undirected edge between two point ids, stored with a < b.
struct Edge {
    PointId a = 0;
    PointId b = 0;
    friend bool operator==(const Edge&, const Edge&) = default;
    friend bool operator<(const Edge& l, const Edge& r) {
        return l.a != r.a ? l.a < r.a : l.b < r.b;
    }
};

// Builds an edge with its endpoints in ascending id order.
inline Edge make_edge(PointId p, PointId q) { return p < q ? Edge{p, q} : Edge{q, p}; }

// Lexicographic (x, y) order on points: the tie-break of the edge order.
inline bool lex_less(const Point& p, const Point& q) {
    return p.x != q.x ? p.x < q.x : p.y < q.y;
}

}  // namespace peel
