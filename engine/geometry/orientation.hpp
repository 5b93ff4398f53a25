// Exact orientation predicate (CGAL's filtered exact predicate behind a plain function).
#pragma once

#include "peel/types.hpp"

namespace peel {

// +1 when a, b, c turn counter-clockwise, -1 clockwise, 0 when collinear; exact.
int orientation(const Point& a, const Point& b, const Point& c);

}  // namespace peel
