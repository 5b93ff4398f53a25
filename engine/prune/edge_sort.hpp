// Sorting edges by (a, b) in place.
#pragma once

#include <span>
#include <vector>

#include "peel/types.hpp"

namespace peel::detail {

// Sorts edges by (a, b) in place: a radix sort on the bits of (a, b), in parallel.
void sort_edges(std::span<Edge> edges);

// Sorts edges whose smaller ids lie in [first, end) by (a, b): a counting sort
// by the smaller id (each id has a few edges), then each id's edges by the
// larger. Takes a second array of the edges' size; end - first counters.
void sort_edges_by_smaller(std::vector<Edge>& edges, PointId first, PointId end);

}  // namespace peel::detail
