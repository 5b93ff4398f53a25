// Running the chosen path (tiled, or the global oracle) on the input or on a
// subset of its ids, and the id-set arithmetic the later passes need.
#pragma once

#include <span>
#include <vector>

#include "engine/pipeline/stages.hpp"
#include "peel/reconstruct.hpp"

namespace peel::detail {

// The plan of a run through Steps 1-2 to the curves, with the options' ϑ and chain filter.
PathPlan full_plan(const Options& options);

// Runs the chosen path inside the current arena and gives the noise verdict;
// summary comes back by id.
Reconstruction run_path(std::span<const Point> points, const Options& options, const PathPlan& plan,
                        StarSummary& summary);

// The ids in [0, n) that are not in `skipped` (ascending).
std::vector<PointId> ids_except(std::size_t n, std::span<const PointId> skipped);

// Steps 1-2, ϑ and curves on the vertices with the given ids (ascending), renamed to input ids;
// centres: they are μ centres (see PathPlan::theta_real_pieces).
Reconstruction reconstruct_ids(std::span<const Point> points, const Options& options, std::span<const PointId> ids,
                               bool centres = false);

// The ids of `from` that are not in `without` (both ascending).
std::vector<PointId> ids_minus(std::span<const PointId> from, std::span<const PointId> without);

// The ids in either list (both ascending).
std::vector<PointId> ids_union(std::span<const PointId> a, std::span<const PointId> b);

// Adds the work of a later pass (points triangulated, its time as the "outliers" stage) to s.
void add_pass_time(Stats& s, const Stats& pass);

// Takes the graph, the curves and their counts from a later pass into r, which
// keeps the counts of its input (points, vertices, flowers, noise verdict).
void adopt_later_pass(Reconstruction& r, Reconstruction&& pass);

}  // namespace peel::detail
