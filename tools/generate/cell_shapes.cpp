// The cell contents of each scene kind (see cell_shapes.hpp).
#include "cell_shapes.hpp"

#include <algorithm>
#include <cmath>

namespace peel::generate::detail {
namespace {

constexpr double kIslandGap = 0.055;  // gap around the island in a hole, in cells

// Open curves are laid out so that Peel cannot join two curve ends (see the end
// guard in open_ends.cpp for the rule). An end is "exposed" towards directions in which a
// far point would span an empty disk with it; each open shape is built so that
// its exposed directions lie within about 75 degrees of one local direction
// (face), and every open shape of a scene is turned so that its face points
// the same way (open_dir, within kTurn). Two ends can then never be exposed
// towards each other. The shapes:
//  - a spiral (1.2 to 1.6 turns): the inner end is enclosed by the next turn,
//    the outer end is exposed only outwards, ahead of itself;
//  - a C-shaped circular arc (230 to 260 degrees, optionally with a sine wave
//    along it) with a small closed "plug" circle in its mouth, which keeps the
//    two ends of the C from seeing each other; the ends are exposed only
//    towards the mouth.
constexpr double kTurn = kPi * 10.0 / 180.0;  // spread of the facing direction

}  // namespace

// Turns open shape i so that its face points along dir (within kTurn), carrying its plug.
void turn_open(std::vector<Shape>& shapes, std::size_t i, Rng& rng, double dir) {
    Shape& s = shapes[i];
    const double rot = dir - s.face + rng.uniform(-kTurn, kTurn);
    s.cos_r = std::cos(rot);
    s.sin_r = std::sin(rot);
    if (s.plugged) shapes[i + 1].centre = s.centre + rotate(s, s.plug_at);
}

// A shape of a form with random rotation and phase, measured.
Shape ShapeMaker::make(Form form, double a, double b, double c, int k, Vec centre) {
    Shape s;
    s.form = form;
    s.a = a;
    s.b = b;
    s.c = c;
    s.k = k;
    s.phase = rng_.uniform(0.0, 2.0 * kPi);
    const double rot = rng_.uniform(0.0, 2.0 * kPi);
    s.cos_r = std::cos(rot);
    s.sin_r = std::sin(rot);
    s.centre = centre;
    measure(s, verts_, cum_);
    return s;
}

// A closed curve (circle, ellipse or blob) inside the annulus r(1 -+ delta).
Shape ShapeMaker::ring(double r, double max_delta, Vec centre) {
    const auto form = static_cast<int>(rng_.below(3));
    const double delta = max_delta * rng_.uniform(0.3, 1.0);
    if (form == 0 || delta <= 0.0) return make(Form::circle, r, 0.0, 0.0, 0, centre);
    if (form == 1) return make(Form::ellipse, r * (1.0 + delta), r * (1.0 - delta), 0.0, 0, centre);
    const int lobes = 3 + static_cast<int>(rng_.below(3));
    const double amp = std::min({delta, 0.15, 2.5 / (lobes * lobes)});
    return make(Form::blob, r, 0.0, amp, lobes, centre);
}

// One closed curve of random size.
void ShapeMaker::single(std::vector<Shape>& out) {
    const double extent = rng_.uniform(0.15, 0.40);
    const double delta = rng_.uniform(0.0, 0.35);
    out.push_back(ring(extent / (1.0 + delta), delta));
}

// Nested closed curves: concentric rings or an outer curve with holes.
void ShapeMaker::nested(std::vector<Shape>& out) {
    if (rng_.below(2) == 0) {
        concentric(out);
    } else {
        holes(out);
    }
}

// Three or four concentric rings (nesting depth 3 to 4).
void ShapeMaker::concentric(std::vector<Shape>& out) {
    double outer = rng_.uniform(0.34, 0.40);
    for (int ring_no = 0; ring_no < 4; ++ring_no) {
        const double delta = rng_.uniform(0.0, 0.08);
        const double r = outer / (1.0 + delta);
        if (r < 0.05) break;
        out.push_back(ring(r, delta));
        outer = r * (1.0 - delta) - kGap;
    }
}

// An outer curve with two or three holes; the first hole holds an island.
void ShapeMaker::holes(std::vector<Shape>& out) {
    const double delta = rng_.uniform(0.0, 0.06);
    const double r = rng_.uniform(0.36, 0.40) / (1.0 + delta);
    out.push_back(ring(r, delta));
    const int count = 2 + static_cast<int>(rng_.below(2));
    const double orbit = 0.16;
    const double hole = std::min(r * (1.0 - delta) - kGap - orbit,
                                 orbit * std::sin(kPi / count) - kGap / 2);
    const double turn = rng_.uniform(0.0, 2.0 * kPi);
    for (int h = 0; h < count; ++h) {
        const double ang = turn + 2.0 * kPi * h / count;
        const Vec at{orbit * std::cos(ang), orbit * std::sin(ang)};
        if (h == 0) {
            out.push_back(make(Form::circle, hole, 0.0, 0.0, 0, at));
            out.push_back(make(Form::circle, hole - kIslandGap, 0.0, 0.0, 0, at));
        } else {
            const double hd = rng_.uniform(0.0, 0.05);
            out.push_back(ring(hole / (1.0 + hd), hd, at));
        }
    }
}

// One open curve (a spiral, or a plugged C-arc) facing open_dir.
void ShapeMaker::open(std::vector<Shape>& out) {
    if (rng_.below(2) == 0) {
        spiral(out);
    } else {
        plugged_arc(out);
    }
}

// An Archimedean spiral of 1.2 to 1.6 turns.
void ShapeMaker::spiral(std::vector<Shape>& out) {
    const double turns = rng_.uniform(1.2, 1.6);
    const int sign = rng_.below(2) == 0 ? 1 : -1;
    const double inner = rng_.uniform(0.05, 0.07);
    Shape s = make(Form::spiral, inner, rng_.uniform(0.30, 0.40), 2.0 * kPi * turns, sign);
    s.face = sign * (s.c + kPi / 9.0);  // outwards at the outer end, 20 degrees ahead
    out.push_back(s);
    turn_open(out, out.size() - 1, rng_, open_dir_);
}

// A C-shaped arc (maybe with a sine wave along it) with a plug circle in its mouth.
void ShapeMaker::plugged_arc(std::vector<Shape>& out) {
    const double angle = rng_.uniform(kPi * 230.0 / 180.0, kPi * 260.0 / 180.0);
    const double a = rng_.uniform(0.25, 0.36);
    const int half_waves = rng_.below(2) == 0 ? 4 + static_cast<int>(rng_.below(5)) : 0;
    const double omega = kPi * half_waves / angle;
    Shape s = make(Form::arc, a, 0.0, angle, half_waves);
    s.d = half_waves > 0 ? std::min(0.04, 2.5 / (omega * omega)) * rng_.uniform(0.5, 1.0) : 0.0;
    measure(s, verts_, cum_);
    s.face = kPi;
    s.plugged = true;
    s.plug_at = {a * std::cos(angle / 2.0), 0.0};
    const double mouth = a * (1.0 - s.d) * std::sin(angle / 2.0) - kGap;
    out.push_back(s);
    out.push_back(make(Form::circle, std::max(0.045, mouth * rng_.uniform(0.35, 0.7)), 0.0, 0.0, 0));
    turn_open(out, out.size() - 2, rng_, open_dir_);
}

// One figure-eight (lemniscate of Gerono), crossing itself once.
void ShapeMaker::figure8(std::vector<Shape>& out) {
    const double a = rng_.uniform(0.22, 0.40);
    out.push_back(make(Form::figure8, a, a * rng_.uniform(0.8, 1.4), 0.0, 0));
}

// A ring around a square of the given half-diagonal (the lattice block).
void ShapeMaker::block_ring(double half_diagonal, std::vector<Shape>& out) {
    out.push_back(make(Form::circle, std::max(0.15, half_diagonal + kGap), 0.0, 0.0, 0));
}

// The contents of one ordinary cell of a scene kind.
void ShapeMaker::fill(Kind kind, std::vector<Shape>& out) {
    switch (kind) {
    case Kind::circles: single(out); return;
    case Kind::nested: nested(out); return;
    case Kind::arcs: open(out); return;
    case Kind::figure8: figure8(out); return;
    case Kind::mixed:
    case Kind::lattice: {
        const double u = rng_.uniform();
        if (u < 0.40) {
            single(out);
        } else if (u < 0.65) {
            nested(out);
        } else {
            open(out);
        }
        return;
    }
    }
}

}  // namespace peel::generate::detail
