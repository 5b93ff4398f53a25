// Step 2, the degree constraint (DESIGN 2.5).
#pragma once

#include <span>
#include <vector>

#include "peel/types.hpp"

namespace peel {

// Keeps the edges of graph that are among the two shortest at both endpoints; sorted.
std::vector<Edge> apply_degree_constraint(std::span<const Point> points, std::span<const Edge> graph);

}  // namespace peel
