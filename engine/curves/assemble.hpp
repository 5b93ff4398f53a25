// Curve assembly: components of the final graph become curves (docs/design.md §8).
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "peel/curves.hpp"
#include "peel/types.hpp"

namespace peel::detail {

// The curves of a final edge set and its vertices without edges.
struct Assembled {
    Curves curves;
    std::vector<PointId> isolated;  // ascending
};

// Splits the graph at vertices of degree != 2 into open curves; the remaining
// cycles are closed curves. Curves come in a canonical order that depends on
// coordinates only: closed curves, then open ones, each by their coordinates.
// Every point is a vertex except the ids in `skipped` (ascending: the duplicates).
// edges_read, if set, is called as soon as the edges are no longer read: the
// caller may then change them (in another task) while the curves are built.
Assembled assemble_curves(std::span<const Point> points, std::span<const PointId> skipped,
                          std::span<const Edge> edges, const std::function<void()>& edges_read = {});

// Sets depth and parent of every closed curve and orients it: counter-clockwise
// at even depth, clockwise at odd depth. Curves must not cross (DT edges never do).
void nest_closed_curves(Curves& curves, std::span<const Point> points);

}  // namespace peel::detail
