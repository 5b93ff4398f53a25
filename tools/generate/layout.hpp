// The layout of a scene: its grid of cells, the shapes of every cell placed
// in scene units, the lattice block, and the samples each curve gets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "kinds.hpp"
#include "rng.hpp"
#include "shapes.hpp"

namespace peel::generate::detail {

// The lattice block: a k x k square of all integer points.
struct Block {
    std::int64_t x0 = 0, y0 = 0, k = 0;  // lattice units
    Vec lo, hi;                          // the same square in scene units
};

// All curves of a scene, before sampling.
struct Layout {
    double side = 0.0;      // domain [0, side]^2
    double cell = 0.0;      // cell size
    std::size_t grid = 0;   // grid x grid cells
    double sigma = 1.0;     // lattice units per scene unit
    double open_dir = 0.0;  // direction the openings of open curves face
    std::vector<Shape> shapes;           // ordered by cell
    std::vector<std::size_t> cell_begin; // shapes of cell c: [cell_begin[c], cell_begin[c + 1])
    Block block;
    bool has_block = false;
    double spacing = 0.0;   // mean sample spacing
    std::size_t closed_fallbacks = 0;  // diagnostics: open curves the end guard had to close,
    std::size_t redraws = 0;           // and how often it re-drew one
};

// The centre of a grid cell.
Vec cell_middle(const Layout& lay, std::size_t cell);

// A random offset that keeps a group of the given reach inside its cell box.
Vec jitter_offset(double reach, double box, Rng& rng);

// Lays out the shapes of a scene kind on a grid sized for n curve samples.
Layout make_layout(Kind kind, std::size_t points, std::size_t curve_points, Rng& rng);

// Allocates samples, dropping curves too short to get their minimum, and sets the spacing.
void allocate(Layout& lay, std::size_t n);

}  // namespace peel::generate::detail
