// Direct access to the Delaunay triangulation peel works on (for checks and tools).
#pragma once

#include <span>
#include <vector>

#include "peel/types.hpp"

namespace peel {

// The finite Delaunay edges of the distinct points (duplicates folded onto the smallest id), sorted.
std::vector<Edge> delaunay_edges(std::span<const Point> points);

}  // namespace peel
