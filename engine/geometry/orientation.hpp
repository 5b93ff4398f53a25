// Exact orientation predicate: an inline floating-point filter in front of
// CGAL's exact predicate.
#pragma once

#include <cmath>

#include "peel/types.hpp"

namespace peel {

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

}  // namespace peel
