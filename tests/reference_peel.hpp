// A deliberately plain implementation of docs/design.md (Semantics), the oracle of the tests.
#pragma once

#include <span>
#include <vector>

#include "peel/types.hpp"

namespace peel::testing {

// Final edges by the paper's pseudocode: std::map/std::set, the greedy
// longest-first degree pass, no shared code with the engine. Sorted.
std::vector<Edge> reference_edges(std::span<const Point> points);

}  // namespace peel::testing
