// Exact orientation predicate: an inline floating-point filter in front of
// CGAL's exact predicate.
#pragma once

#include <cmath>

#include "peel/types.hpp"

namespace peel::detail {

// The exact orientation of a, b, c (CGAL); called when the filter cannot decide.
int orientation_exact(const Point& a, const Point& b, const Point& c);

// +1 when a, b, c turn counter-clockwise, -1 clockwise, 0 when collinear; exact.
inline int orientation(const Point& a, const Point& b, const Point& c) {
    // Shewchuk's static error bound for the 2x2 determinant, (3 + 16 eps) eps.
    constexpr double kErrorBound = 3.3306690738754716e-16;
    constexpr double kSmallest = 1e-280;  // below this the bound could fail to underflow
    const double left = (a.x - c.x) * (b.y - c.y);
    const double right = (a.y - c.y) * (b.x - c.x);
    const double det = left - right;
    const double sum = std::fabs(left) + std::fabs(right);
    if (sum > kSmallest && std::fabs(det) > kErrorBound * sum && std::isfinite(sum))
        return det > 0 ? 1 : -1;
    return orientation_exact(a, b, c);
}

// True for a coordinate that is 0 or of magnitude in [2^-197, 2^249]. Two
// such coordinates are equal or differ by 2^-250 to 2^250 (a nonzero
// difference of two of them is at least an ulp of 2^-197 or the larger
// magnitude), the premise of the tiles' in-circle filter.
inline bool in_filter_range(double c) {
    const double m = std::fabs(c);
    return m == 0 || (m >= 0x1p-197 && m <= 0x1p249);
}

// True when s would change the hull edge pq of a triangulation: s lies
// strictly left of p->q (the outside, when p and q are the ccw and cw ends
// of an infinite face's edge) or on the segment between p and q.
inline bool beyond_hull_edge(const Point& p, const Point& q, const Point& s) {
    const int side = orientation(p, q, s);
    if (side != 0) return side > 0;
    return lex_less(p, q) ? lex_less(p, s) && lex_less(s, q) : lex_less(q, s) && lex_less(s, p);
}

}  // namespace peel::detail
