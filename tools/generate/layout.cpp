// Laying out a scene: the grid sized for the sample count, one group of shapes
// per cell jittered inside it, the lattice block in the centre cell, and the
// samples split over the curves by length.
#include "layout.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <utility>

#include "cell_shapes.hpp"

namespace peel::generate::detail {
namespace {

constexpr double kCellSpacings = 300.0;  // target cell size, in sample spacings
constexpr double kLatticeCell = 1500.0;  // cell size in lattice units
constexpr double kBlockFraction = 0.05;  // share of points in the lattice block

// Mean curve length per cell (in cells) of each kind, measured; sizes the grid.
constexpr std::array<double, 6> kLengthPerCell = {1.55, 5.2, 1.9, 2.45, 2.45, 2.0};

// Scales a group of cell-unit shapes to the scene and jitters it inside its cell.
void place_group(std::vector<Shape>& shapes, std::size_t first, std::size_t cell, const Layout& lay,
                 Rng& rng, bool jitter) {
    double reach = 0.0;
    for (std::size_t i = first; i < shapes.size(); ++i)
        reach = std::max(reach, std::sqrt(norm2(shapes[i].centre)) + shapes[i].extent);
    const Vec offset = jitter ? jitter_offset(reach, kHalfBox, rng) : Vec{};
    const Vec middle = cell_middle(lay, cell);
    const double c = lay.cell;
    for (std::size_t i = first; i < shapes.size(); ++i) {
        Shape& s = shapes[i];
        s.a *= c;
        s.b *= c;
        s.plug_at = s.plug_at * c;
        s.centre = middle + (s.centre + offset) * c;
        s.length *= c;
        s.extent *= c;
        s.cell = cell;
    }
}

// Side of the lattice block for a scene of n points (0 if none), capped to fit its ring.
std::int64_t block_side(std::size_t points, const Layout& lay) {
    const double wanted_side = std::floor(std::sqrt(kBlockFraction * static_cast<double>(points)));
    const auto wanted = static_cast<std::int64_t>(wanted_side);
    const auto cap = static_cast<std::int64_t>(std::floor(0.51 * lay.cell * lay.sigma));
    return std::min(wanted, cap);
}

// Puts the lattice block in the middle of the centre cell, with a ring around it.
void add_block(std::size_t points, Layout& lay, ShapeMaker& maker, Rng& rng) {
    const std::size_t mid = lay.grid / 2;
    const std::size_t cell = mid * lay.grid + mid;
    Block& bl = lay.block;
    bl.k = block_side(points, lay);
    const double middle = (static_cast<double>(mid) + 0.5) * lay.cell;
    bl.x0 = std::llround(middle * lay.sigma - static_cast<double>(bl.k - 1) / 2.0);
    bl.y0 = bl.x0;
    bl.lo = {static_cast<double>(bl.x0) / lay.sigma, static_cast<double>(bl.y0) / lay.sigma};
    bl.hi = bl.lo + Vec{1.0, 1.0} * (static_cast<double>(bl.k - 1) / lay.sigma);
    lay.has_block = bl.k > 0;
    const std::size_t first = lay.shapes.size();
    const double half_diagonal = static_cast<double>(bl.k) / lay.sigma / lay.cell * std::numbers::sqrt2 / 2.0;
    maker.block_ring(half_diagonal, lay.shapes);
    place_group(lay.shapes, first, cell, lay, rng, false);
}

// Splits n samples over the shapes in proportion to length (largest remainder).
void split_samples(std::vector<Shape>& shapes, std::size_t n) {
    double total = 0.0;
    for (const Shape& s : shapes) total += s.length;
    std::vector<std::pair<double, std::size_t>> order;  // (fraction, index)
    order.reserve(shapes.size());
    std::size_t given = 0;
    for (std::size_t i = 0; i < shapes.size(); ++i) {
        const double quota = static_cast<double>(n) * shapes[i].length / total;
        const double whole = std::floor(quota);
        shapes[i].samples = std::min(n, static_cast<std::size_t>(whole));
        given += shapes[i].samples;
        order.emplace_back(quota - whole, i);
    }
    std::sort(order.begin(), order.end(), [](const auto& l, const auto& r) {
        return l.first != r.first ? l.first > r.first : l.second < r.second;
    });
    for (std::size_t j = 0; given < n && !order.empty(); j = (j + 1) % order.size(), ++given)
        ++shapes[order[j].second].samples;
}

}  // namespace

// The centre of a grid cell.
Vec cell_middle(const Layout& lay, std::size_t cell) {
    return {(static_cast<double>(cell % lay.grid) + 0.5) * lay.cell,
            (static_cast<double>(cell / lay.grid) + 0.5) * lay.cell};
}

// A random offset that keeps a group of the given reach inside its cell box.
Vec jitter_offset(double reach, double box, Rng& rng) {
    const double room = std::max(0.0, box - reach);
    return {rng.uniform(-room, room), rng.uniform(-room, room)};
}

// Lays out the shapes of a scene kind on a grid sized for n curve samples.
Layout make_layout(Kind kind, std::size_t points, std::size_t curve_points, Rng& rng) {
    Layout lay;
    lay.side = 10.0 * std::sqrt(static_cast<double>(points));
    const double per_cell = kLengthPerCell[static_cast<std::size_t>(kind)] * kCellSpacings;
    lay.grid = std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(
                                            std::sqrt(static_cast<double>(curve_points) / per_cell))));
    const bool lattice = kind == Kind::lattice;
    if (lattice && points >= 20) lay.grid = std::max<std::size_t>(lay.grid, 2);
    lay.cell = lay.side / static_cast<double>(lay.grid);
    lay.sigma = std::max(kLatticeCell / lay.cell, 0.2);
    lay.open_dir = rng.uniform(0.0, 2.0 * kPi);
    ShapeMaker maker(rng, lay.open_dir);
    const std::size_t centre_cell = (lay.grid / 2) * lay.grid + lay.grid / 2;
    for (std::size_t cell = 0; cell < lay.grid * lay.grid; ++cell) {
        if (lattice && lay.grid >= 2 && cell == centre_cell) {
            add_block(points, lay, maker, rng);
            continue;
        }
        const std::size_t first = lay.shapes.size();
        maker.fill(kind, lay.shapes);
        place_group(lay.shapes, first, cell, lay, rng, true);
    }
    return lay;
}

// Allocates samples, dropping curves too short to get their minimum, and sets the spacing.
void allocate(Layout& lay, std::size_t n) {
    for (;;) {
        if (lay.shapes.empty() || n == 0) {
            lay.shapes.clear();
            break;
        }
        split_samples(lay.shapes, n);
        const auto starved = [](const Shape& s) { return s.samples < min_samples(s); };
        if (std::none_of(lay.shapes.begin(), lay.shapes.end(), starved)) break;
        for (std::size_t i = 0; i + 1 < lay.shapes.size(); ++i)
            if (lay.shapes[i].plugged && starved(lay.shapes[i + 1])) lay.shapes[i].plugged = false;
        std::erase_if(lay.shapes, starved);
    }
    double total = 0.0;
    for (const Shape& s : lay.shapes) total += s.length;
    lay.spacing = n > 0 ? total / static_cast<double>(n) : 0.0;
    lay.cell_begin.assign(lay.grid * lay.grid + 1, 0);
    for (const Shape& s : lay.shapes) ++lay.cell_begin[s.cell + 1];
    std::partial_sum(lay.cell_begin.begin(), lay.cell_begin.end(), lay.cell_begin.begin());
}

}  // namespace peel::generate::detail
