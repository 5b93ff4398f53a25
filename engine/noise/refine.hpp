// The refined curve (beyond the paper): the polygon through the μ centres is
// coarse, its vertices anywhere across the noisy band. Each curve is
// resampled at least kRefineSubdivision times denser (no refined edge longer
// than μ / 2); every vertex is moved along the curve's normal to the mean of
// the input points within μ of it, then onto a local quadratic fit of the
// points within μ across the curve, in a window along it chosen per vertex
// (the widest that agrees with the narrower ones): the middle of the band.
// One index query serves kFitBlock consecutive vertices.
// Same curves, same kinds, nesting and order; new coordinates.
#pragma once

#include <cstddef>
#include <span>

#include "peel/curves.hpp"
#include "peel/reconstruct.hpp"
#include "peel/types.hpp"

namespace peel::detail {

// Vertices each coarse edge becomes at least.
constexpr std::size_t kRefineSubdivision = 2;

// The curves moved onto the band's middle. vertices: the input ids the mean
// is taken over (duplicates left out), ascending. Deterministic: every vertex
// is a function of the coarse curve and those points alone, so every path,
// tile size and thread count gives the same bytes.
// spacing: the input's median nearest-neighbour spacing (0 if unknown), which
// bounds how wide the fit's windows grow.
RefinedCurves refine_curves(std::span<const Point> points, std::span<const PointId> vertices, const Curves& coarse,
                            double mu, double spacing);

}  // namespace peel::detail
