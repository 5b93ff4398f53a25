// Duplicate removal: identical coordinates are one vertex with the smallest id (docs/design.md §1).
#pragma once

#include <span>
#include <vector>

#include "peel/types.hpp"

namespace peel::detail {

// The distinct vertices of a point set and the ids that repeat an earlier point.
struct UniquePoints {
    std::vector<PointId> vertices;    // smallest id of each distinct coordinate pair, ascending
    std::vector<PointId> duplicates;  // every other id, ascending
    std::vector<PointId> representative;  // for every id, the smallest id with its coordinates
};

// Splits the ids of points into distinct vertices and duplicates.
UniquePoints deduplicate(std::span<const Point> points);

}  // namespace peel::detail
