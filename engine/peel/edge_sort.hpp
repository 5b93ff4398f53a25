// Sorting edges by (a, b) in place.
#pragma once

#include <span>

#include "peel/types.hpp"

namespace peel {

// Sorts edges by (a, b) in place: a radix sort on the bits of (a, b), in parallel.
void sort_edges(std::span<Edge> edges);

}  // namespace peel
