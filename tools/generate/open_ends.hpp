// The guard of the open curves: re-draws them until Peel cannot join two curve
// ends, so that the truth of a scene is what Peel reconstructs.
#pragma once

#include <cstdint>

#include "layout.hpp"
#include "rng.hpp"
#include "sampling.hpp"

namespace peel::generate::detail {

// Re-draws open curves (their turn and place in their cell, re-sampling cs) until
// no two curve ends see each other across an empty disk; closes hopeless ones.
void guard_open_ends(Layout& lay, CurveSamples& cs, std::uint64_t seed, Rng& rng);

}  // namespace peel::generate::detail
