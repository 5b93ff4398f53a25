// The one strict total order "longer" on edges (docs/design.md §2).
#pragma once

#include "peel/types.hpp"

namespace peel::detail {

// Squared Euclidean length; the engine and the tests are compiled with
// -ffp-contract=off (peel_exact_fp) so this is the same bit pattern on every code path.
inline double squared_length(const Point& p, const Point& q) {
    const double dx = p.x - q.x;
    const double dy = p.y - q.y;
    return dx * dx + dy * dy;
}

// Sort key of an edge: squared length, then its lex-smaller endpoint, then the larger.
struct EdgeKey {
    double length2;
    Point lo;
    Point hi;
};

// Key of the edge pq, a pure function of the two coordinates.
inline EdgeKey edge_key(const Point& p, const Point& q) {
    return lex_less(p, q) ? EdgeKey{squared_length(p, q), p, q} : EdgeKey{squared_length(p, q), q, p};
}

// True when edge key l is shorter than r in the strict total order.
inline bool shorter(const EdgeKey& l, const EdgeKey& r) {
    if (l.length2 != r.length2) return l.length2 < r.length2;
    if (l.lo != r.lo) return lex_less(l.lo, r.lo);
    return lex_less(l.hi, r.hi);
}

// True when edge p1q1 is shorter than edge p2q2.
inline bool shorter(const Point& p1, const Point& q1, const Point& p2, const Point& q2) {
    return shorter(edge_key(p1, q1), edge_key(p2, q2));
}

}  // namespace peel::detail
