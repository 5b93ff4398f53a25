// The contents of a grid cell for each scene kind, in cell units around a
// cell-local origin: closed curves, nested rings and holes, open curves facing
// one direction, figure-eights, and the ring around the lattice block.
#pragma once

#include <cstddef>
#include <vector>

#include "kinds.hpp"
#include "rng.hpp"
#include "shapes.hpp"

namespace peel::generate::detail {

// Turns open shape i so that its face points along dir (within kTurn), carrying its plug.
void turn_open(std::vector<Shape>& shapes, std::size_t i, Rng& rng, double dir);

// Makes shapes, in cell units around a cell-local origin, with random details.
class ShapeMaker {
public:
    // A maker drawing from rng, facing open curves along open_dir.
    ShapeMaker(Rng& rng, double open_dir) : rng_(rng), open_dir_(open_dir) {}

    // The contents of one ordinary cell of a scene kind.
    void fill(Kind kind, std::vector<Shape>& out);
    // A ring around a square of the given half-diagonal (the lattice block).
    void block_ring(double half_diagonal, std::vector<Shape>& out);

private:
    // A shape of a form with random rotation and phase, measured.
    Shape make(Form form, double a, double b, double c, int k, Vec centre = {});
    // A closed curve (circle, ellipse or blob) inside the annulus r(1 -+ delta).
    Shape ring(double r, double max_delta, Vec centre = {});
    // One closed curve of random size.
    void single(std::vector<Shape>& out);
    // Nested closed curves: concentric rings or an outer curve with holes.
    void nested(std::vector<Shape>& out);
    // Three or four concentric rings (nesting depth 3 to 4).
    void concentric(std::vector<Shape>& out);
    // An outer curve with two or three holes; the first hole holds an island.
    void holes(std::vector<Shape>& out);
    // One open curve (a spiral, or a plugged C-arc) facing open_dir.
    void open(std::vector<Shape>& out);
    // An Archimedean spiral of 1.2 to 1.6 turns.
    void spiral(std::vector<Shape>& out);
    // A C-shaped arc (maybe with a sine wave along it) with a plug circle in its mouth.
    void plugged_arc(std::vector<Shape>& out);
    // One figure-eight (lemniscate of Gerono), crossing itself once.
    void figure8(std::vector<Shape>& out);

    Rng& rng_;
    double open_dir_;
    std::vector<Vec> verts_;
    std::vector<double> cum_;
};

}  // namespace peel::generate::detail
