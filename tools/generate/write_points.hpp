// Writing a planned scene into its sink: every curve (with noise, snapped to
// the lattice for that kind), then uniform outliers in the remaining ids.
#pragma once

#include "layout.hpp"
#include "lattice.hpp"
#include "peel/generate/scenes.hpp"
#include "rng.hpp"
#include "sampling.hpp"
#include "sink.hpp"

namespace peel::generate::detail {

// Writes every curve: noise-free samples as they are, or re-sampled with noise; snapped for lattice.
void write_curves(const Layout& lay, CurveSamples& cs, const SceneSpec& spec, IntPointSet* taken,
                  Sink& sink);

// Fills the remaining ids with uniform outliers (integer and unoccupied for lattice).
void write_outliers(const Layout& lay, Rng& rng, IntPointSet* taken, Sink& sink);

}  // namespace peel::generate::detail
