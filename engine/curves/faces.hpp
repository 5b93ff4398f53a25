// Faces of the final edge graph where ϑ made junctions (beyond the paper).
#pragma once

#include <span>
#include <vector>

#include "peel/curves.hpp"
#include "peel/types.hpp"

namespace peel::detail {

// The bounded faces of the planar graph of the curves' edges whose outer ring
// runs through a junction (a vertex of degree 3 or more), each with the pieces
// of the graph directly inside it as holes; none when there is no junction
// (a caller that knows there is none, from junctions_of, need not call it).
// The faces depend on the curves' edges and the coordinates only (canonical
// order: by their shells' coordinate sequences), not on the vertex numbering.
std::vector<Face> junction_faces(std::span<const Point> points, const Curves& curves);

// The junctions among the curves' vertices (ends of three curves or more, a
// loop counting twice), ascending.
std::vector<PointId> junctions_of(const Curves& curves);

}  // namespace peel::detail
