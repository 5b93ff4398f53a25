// The μ stage (docs/design.md §7): flower vertices are candidates, taken greedily in
// a fixed priority order; the simplified set is the selected centres (and,
// when asked, the points within μ of no centre).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "peel/types.hpp"

namespace peel::detail {

// The priority key of a point: a 64-bit hash of its coordinates (smaller first).
std::uint64_t priority_hash(const Point& p);

// True when candidate p comes before q in the greedy order: hash, then (x, y).
bool higher_priority(const Point& p, const Point& q);

// The candidates in greedy order (each hash computed once): the same for every μ.
std::vector<PointId> in_priority_order(std::span<const Point> points, std::span<const PointId> candidates);

// The candidates selected as centres (ascending ids): a candidate is selected
// unless a selected candidate of higher priority lies within mu of it.
// by_priority: the candidates as in_priority_order gives them.
std::vector<PointId> select_centres(std::span<const Point> points, std::span<const PointId> by_priority, double mu);

// Marks (1) the vertices within mu of some centre that are not centres themselves.
// `vertices` are the ids to classify; the result is indexed by id.
std::vector<std::uint8_t> covered_by_centres(std::span<const Point> points, std::span<const PointId> vertices,
                                             std::span<const PointId> centres, double mu);

// The median length of the shortest Delaunay edge over the vertices that have one (0 if none).
double median_spacing(std::span<const Point> points, std::span<const PointId> vertices,
                      std::span<const PointId> nearest);

}  // namespace peel::detail
