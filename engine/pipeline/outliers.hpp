// The outlier rounds of the chain filter (--drop-chains) and, after them,
// `--theta auto` among the curves they kept.
#pragma once

#include <span>
#include <vector>

#include "peel/reconstruct.hpp"

namespace peel::detail {

// With the chain filter: takes outliers (spurs and tails hanging off curves,
// detours in them) out and reconstructs the rest of r's vertices (ids,
// ascending) again, until none is found or after kOutlierRounds rounds. The
// outliers become isolated points.
// Each pass reconstructs a subset, so every path agrees on the result.
void remove_outliers(std::span<const Point> points, const Options& options, std::vector<PointId> ids,
                     Reconstruction& r);

// True when the chain filter and `--theta auto` run together: ϑ then comes
// after the filter and the outlier rounds, among the curves they kept (before
// them, outliers' chains joined to curves at made-up crossings survive the filter).
bool theta_after_filter(const Options& options);

// The options of the passes before ϑ: without ϑ when it comes after the filter.
Options before_theta(const Options& options);

// After the filter: the vertices on r's curves reconstructed once more, with
// ϑ and without the filter; every other vertex of ids (r's vertices,
// ascending) stays isolated and, left out of the last Steps 1-2, is an outlier.
void restore_among_curves(std::span<const Point> points, const Options& options, std::span<const PointId> ids,
                          Reconstruction& r, bool centres);

// The plain pipeline's passes after its first: the outlier rounds (with the
// chain filter), then ϑ among the curves they kept (see theta_after_filter).
// With drop_chains_when_outliers they run only where the first pass found
// outlier chains; elsewhere the result is the first pass's, with ϑ.
void finish_plain(std::span<const Point> points, const Options& options, std::span<const PointId> vertices,
                  Reconstruction& r);

}  // namespace peel::detail
