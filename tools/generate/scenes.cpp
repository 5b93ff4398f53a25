// Synthetic scenes with ground truth: smooth shapes on a jittered grid of cells,
// sampled uniformly in arc length, plus uniform outliers, shuffled.
//
// Scale: the domain is [0, side]^2 with side = 10 * sqrt(points) (1000 at 10^4
// points), so the point density is constant as the count grows. Shapes sit one
// group per grid cell, inside the cell shrunk by 5 % on each side; the number of
// cells is chosen so that the mean sample spacing is about 1/300 of a cell.
// The lattice kind scales that layout by sigma = 1500 / cell (about 5 grid
// units per sample spacing; at least 0.2, so the integer box holds 4x the
// points) and rounds to integers.
#include "peel/generate/scenes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace peel::generate {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::array<std::string_view, 6> kKindNames = {"circles", "nested", "arcs",
                                                        "mixed",   "lattice", "figure8"};
enum class Kind { circles, nested, arcs, mixed, lattice, figure8 };

constexpr int kTable = 512;               // polyline segments per shape when sampling
constexpr int kMeasure = 128;             // polyline segments per shape when measuring
constexpr int kWitness = 48;              // coarse points per shape (endpoint guard)
constexpr double kCellSpacings = 300.0;   // target cell size, in sample spacings
constexpr double kHalfBox = 0.45;         // shapes stay within +-0.45 cell of the centre
constexpr double kGap = 0.06;             // gap between nested curves, in cells
constexpr double kIslandGap = 0.055;      // gap around the island in a hole, in cells
constexpr double kJitter = 0.25;          // along-curve jitter, in spacings
constexpr double kLatticeCell = 1500.0;   // cell size in lattice units
constexpr double kBlockFraction = 0.05;   // share of points in the lattice block
constexpr double kFarPair = 3.0;          // endpoint pairs this far apart (cells) are safe
constexpr PointId kNone = std::numeric_limits<PointId>::max();

// Mean curve length per cell (in cells) of each kind, measured; sizes the grid.
constexpr std::array<double, 6> kLengthPerCell = {1.55, 5.2, 1.9, 2.45, 2.45, 2.0};

// ---------------------------------------------------------------- random numbers

// One splitmix64 step: seeds the generator and hashes keys.
std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// xoshiro256**: small, fast and identical on every platform.
class Rng {
public:
    // A generator for one stream of a seed.
    Rng(std::uint64_t seed, std::uint64_t stream) {
        std::uint64_t state = seed ^ (stream * 0xD1B54A32D192ED03ull);
        for (auto& word : s_) word = splitmix64(state);
    }

    // The next 64 random bits.
    std::uint64_t next() {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }

    // Uniform double in [0, 1) from 53 random bits.
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

    // Uniform double in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

    // Unbiased integer in [0, n), n > 0 (Lemire's multiply-and-reject).
    std::uint64_t below(std::uint64_t n) {
        std::uint64_t low = 0;
        std::uint64_t high = mul_high(next(), n, low);
        if (low < n) {
            const std::uint64_t threshold = (0 - n) % n;
            while (low < threshold) high = mul_high(next(), n, low);
        }
        return high;
    }

private:
    // Rotates x left by k bits.
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

    // The high 64 bits of x * y (the low ones into low), portably.
    static std::uint64_t mul_high(std::uint64_t x, std::uint64_t y, std::uint64_t& low) {
        const std::uint64_t x0 = x & 0xFFFFFFFFu, x1 = x >> 32, y0 = y & 0xFFFFFFFFu, y1 = y >> 32;
        const std::uint64_t p00 = x0 * y0, p01 = x0 * y1, p10 = x1 * y0, p11 = x1 * y1;
        const std::uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFu) + (p10 & 0xFFFFFFFFu);
        low = (mid << 32) | (p00 & 0xFFFFFFFFu);
        return p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    }
    std::array<std::uint64_t, 4> s_{};
};

// Independent random streams, so that e.g. noise does not move the layout.
enum Stream : std::uint64_t {
    layout_stream = 1,
    jitter_stream,
    noise_stream,
    outlier_stream,
    shuffle_stream,
};

// ---------------------------------------------------------------- geometry

// A plane vector.
struct Vec {
    double x = 0.0;
    double y = 0.0;
};

// Vector sum, difference and scaling.
Vec operator+(Vec p, Vec q) { return {p.x + q.x, p.y + q.y}; }
Vec operator-(Vec p, Vec q) { return {p.x - q.x, p.y - q.y}; }
Vec operator*(Vec p, double k) { return {p.x * k, p.y * k}; }

// Squared length.
double norm2(Vec p) { return p.x * p.x + p.y * p.y; }

// The parametric curve families.
enum class Form { circle, ellipse, blob, arc, spiral, figure8 };

// One curve: a form with its parameters, rotated and placed in the scene.
struct Shape {
    Form form = Form::circle;
    double a = 0.0, b = 0.0, c = 0.0, d = 0.0;  // form parameters, see local_point
    int k = 0;                                  // lobes (blob), half-waves (arc), turn sign (spiral)
    double phase = 0.0;
    Vec centre;
    double cos_r = 1.0, sin_r = 0.0;   // rotation
    std::size_t cell = 0;
    double length = 0.0;               // arc length
    double extent = 0.0;               // largest distance of a curve point from the centre
    std::size_t samples = 0;
    double face = 0.0;                 // open curves: local direction their exposed ends face
    bool plugged = false;              // open curves: the next shape is the plug in their mouth
    Vec plug_at;                       // the plug's centre, local to this shape (unrotated)
};

// Whether a form is a closed curve.
bool is_closed(Form form) { return form != Form::arc && form != Form::spiral; }

// The point of the curve at parameter t in [0, 1], before rotation and placement.
Vec local_point(const Shape& s, double t) {
    const double th = 2.0 * kPi * t;
    switch (s.form) {
    case Form::circle: return {s.a * std::cos(th), s.a * std::sin(th)};
    case Form::ellipse: return {s.a * std::cos(th), s.b * std::sin(th)};
    case Form::blob: {
        const double r = s.a * (1.0 + s.c * std::sin(s.k * th + s.phase));
        return {r * std::cos(th), r * std::sin(th)};
    }
    case Form::arc: {  // radius a waving by d over k half-waves, opening angle c, shifted by b
        const double r = s.a * (1.0 + s.d * std::cos(kPi * s.k * t));
        const double ang = (t - 0.5) * s.c;
        return {r * std::cos(ang) - s.b, r * std::sin(ang)};
    }
    case Form::spiral: {  // from radius a to radius b over c radians, turning with sign k
        const double r = s.a + (s.b - s.a) * t;
        return {r * std::cos(s.c * t), s.k * r * std::sin(s.c * t)};
    }
    case Form::figure8: return {s.a * std::sin(th), s.b * std::sin(th) * std::cos(th)};
    }
    return {};
}

// Rotates a local vector by the shape's rotation.
Vec rotate(const Shape& s, Vec p) { return {s.cos_r * p.x - s.sin_r * p.y, s.sin_r * p.x + s.cos_r * p.y}; }

// Rotates and translates a local point into the scene.
Vec place(const Shape& s, Vec p) { return s.centre + rotate(s, p); }

// The scene point of the curve at parameter t.
Vec shape_point(const Shape& s, double t) { return place(s, local_point(s, t)); }

// Fills a local polyline of the given segments and its cumulative arc length.
void trace(const Shape& s, int segments, std::vector<Vec>& verts, std::vector<double>& cum) {
    verts.resize(segments + 1);
    cum.resize(segments + 1);
    cum[0] = 0.0;
    verts[0] = local_point(s, 0.0);
    for (int j = 1; j <= segments; ++j) {
        verts[j] = local_point(s, static_cast<double>(j) / segments);
        cum[j] = cum[j - 1] + std::sqrt(norm2(verts[j] - verts[j - 1]));
    }
}

// Sets the length and extent of a shape from its polyline.
void measure(Shape& s, std::vector<Vec>& verts, std::vector<double>& cum) {
    trace(s, kMeasure, verts, cum);
    s.length = cum[kMeasure];
    double far2 = 0.0;
    for (const Vec& v : verts) far2 = std::max(far2, norm2(v));
    s.extent = std::sqrt(far2);
}

// ---------------------------------------------------------------- cell contents

// Open curves are laid out so that Peel cannot join two curve ends (see the end
// guard below for the rule). An end is "exposed" towards directions in which a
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

// Turns open shape i so that its face points along dir (within kTurn), carrying its plug.
void turn_open(std::vector<Shape>& shapes, std::size_t i, Rng& rng, double dir) {
    Shape& s = shapes[i];
    const double rot = dir - s.face + rng.uniform(-kTurn, kTurn);
    s.cos_r = std::cos(rot);
    s.sin_r = std::sin(rot);
    if (s.plugged) shapes[i + 1].centre = s.centre + rotate(s, s.plug_at);
}

// Makes shapes, in cell units around a cell-local origin, with random details.
class ShapeMaker {
public:
    // A maker drawing from rng, facing open curves along open_dir.
    ShapeMaker(Rng& rng, double open_dir) : rng_(rng), open_dir_(open_dir) {}

    // A shape of a form with random rotation and phase, measured.
    Shape make(Form form, double a, double b, double c, int k, Vec centre = {}) {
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
    Shape ring(double r, double max_delta, Vec centre = {}) {
        const auto form = static_cast<int>(rng_.below(3));
        const double delta = max_delta * rng_.uniform(0.3, 1.0);
        if (form == 0 || delta <= 0.0) return make(Form::circle, r, 0.0, 0.0, 0, centre);
        if (form == 1) return make(Form::ellipse, r * (1.0 + delta), r * (1.0 - delta), 0.0, 0, centre);
        const int lobes = 3 + static_cast<int>(rng_.below(3));
        const double amp = std::min({delta, 0.15, 2.5 / (lobes * lobes)});
        return make(Form::blob, r, 0.0, amp, lobes, centre);
    }

    // One closed curve of random size.
    void single(std::vector<Shape>& out) {
        const double extent = rng_.uniform(0.15, 0.40);
        const double delta = rng_.uniform(0.0, 0.35);
        out.push_back(ring(extent / (1.0 + delta), delta));
    }

    // Nested closed curves: concentric rings or an outer curve with holes.
    void nested(std::vector<Shape>& out) {
        if (rng_.below(2) == 0) {
            concentric(out);
        } else {
            holes(out);
        }
    }

    // Three or four concentric rings (nesting depth 3 to 4).
    void concentric(std::vector<Shape>& out) {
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
    void holes(std::vector<Shape>& out) {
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
    void open(std::vector<Shape>& out) {
        if (rng_.below(2) == 0) {
            spiral(out);
        } else {
            plugged_arc(out);
        }
    }

    // An Archimedean spiral of 1.2 to 1.6 turns.
    void spiral(std::vector<Shape>& out) {
        const double turns = rng_.uniform(1.2, 1.6);
        const int sign = rng_.below(2) == 0 ? 1 : -1;
        const double inner = rng_.uniform(0.05, 0.07);
        Shape s = make(Form::spiral, inner, rng_.uniform(0.30, 0.40), 2.0 * kPi * turns, sign);
        s.face = sign * (s.c + kPi / 9.0);  // outwards at the outer end, 20 degrees ahead
        out.push_back(s);
        turn_open(out, out.size() - 1, rng_, open_dir_);
    }

    // A C-shaped arc (maybe with a sine wave along it) with a plug circle in its mouth.
    void plugged_arc(std::vector<Shape>& out) {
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
    void figure8(std::vector<Shape>& out) {
        const double a = rng_.uniform(0.22, 0.40);
        out.push_back(make(Form::figure8, a, a * rng_.uniform(0.8, 1.4), 0.0, 0));
    }

    // A ring around a square of the given half-diagonal (the lattice block).
    void block_ring(double half_diagonal, std::vector<Shape>& out) {
        out.push_back(make(Form::circle, std::max(0.15, half_diagonal + kGap), 0.0, 0.0, 0));
    }

    // The contents of one ordinary cell of a scene kind.
    void fill(Kind kind, std::vector<Shape>& out) {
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

private:
    Rng& rng_;
    double open_dir_;
    std::vector<Vec> verts_;
    std::vector<double> cum_;
};

// ---------------------------------------------------------------- layout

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
Vec cell_middle(const Layout& lay, std::size_t cell) {
    return {(static_cast<double>(cell % lay.grid) + 0.5) * lay.cell,
            (static_cast<double>(cell / lay.grid) + 0.5) * lay.cell};
}

// A random offset that keeps a group of the given reach inside its cell box.
Vec jitter_offset(double reach, double box, Rng& rng) {
    const double room = std::max(0.0, box - reach);
    return {rng.uniform(-room, room), rng.uniform(-room, room)};
}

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

// Fewest samples a curve needs.
std::size_t min_samples(const Shape& s) { return is_closed(s.form) ? 3 : 2; }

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

// ---------------------------------------------------------------- sampling

// A random stream of its own for each shape, so a shape can be re-sampled alone.
Rng shape_rng(std::uint64_t seed, Stream stream, std::size_t index) {
    return Rng(seed, (static_cast<std::uint64_t>(stream) << 40) + index);
}

// Reusable buffers for tracing a shape.
struct Scratch {
    std::vector<Vec> verts;
    std::vector<double> cum;
};

// Wraps (closed) or clamps (open) an arc-length position into [0, length].
double fold(double at, double length, bool closed) {
    return closed ? at - length * std::floor(at / length) : std::clamp(at, 0.0, length);
}

// Samples shape `index` uniformly in arc length with jitter (and perpendicular noise) into out.
// clean, if set, receives the noise-free positions.
void sample_shape(const Shape& s, std::size_t index, std::uint64_t seed, double noise, Scratch& sc,
                  Vec* out, Vec* clean = nullptr) {
    trace(s, kTable, sc.verts, sc.cum);
    Rng jitter = shape_rng(seed, jitter_stream, index);
    Rng wobble = shape_rng(seed, noise_stream, index);
    const std::vector<double>& cum = sc.cum;
    const double length = cum[kTable];
    const double step = length / static_cast<double>(s.samples);
    const bool closed = is_closed(s.form);
    const double start = closed ? jitter.uniform() : 0.5;
    int seg = 0;  // walks forward; positions only fall back after a wrap
    for (std::size_t i = 0; i < s.samples; ++i) {
        const double slot = static_cast<double>(i) + start + jitter.uniform(-kJitter, kJitter);
        const double at = fold(slot * step, length, closed);
        if (at < cum[seg]) seg = 0;
        while (seg < kTable - 1 && cum[seg + 1] <= at) ++seg;
        const double run = cum[seg + 1] - cum[seg];
        const double frac = run > 0.0 ? std::min(1.0, (at - cum[seg]) / run) : 0.0;
        Vec p = local_point(s, (seg + frac) / kTable);
        if (clean) clean[i] = place(s, p);
        if (noise > 0.0) {
            const Vec d = sc.verts[seg + 1] - sc.verts[seg];
            const double len = std::sqrt(norm2(d));
            if (len > 0.0) p = p + Vec{-d.y / len, d.x / len} * (noise * wobble.uniform(-1.0, 1.0));
        }
        out[i] = place(s, p);
    }
}

// Whether shape k is an open curve or the plug of one (the shapes the end guard moves).
bool in_open_group(const std::vector<Shape>& shapes, std::size_t k) {
    return !is_closed(shapes[k].form) || (k > 0 && shapes[k - 1].plugged);
}

// The noise-free samples of the open curves and their plugs (the end guard's witnesses).
struct CurveSamples {
    static constexpr std::size_t kAbsent = std::numeric_limits<std::size_t>::max();
    std::vector<Vec> pts;
    std::vector<std::size_t> begin;  // samples of shape k start at begin[k], or kAbsent

    CurveSamples() = default;

    // Samples the open groups of a layout.
    CurveSamples(const Layout& lay, std::uint64_t seed) : begin(lay.shapes.size(), kAbsent) {
        std::size_t total = 0;
        for (std::size_t k = 0; k < lay.shapes.size(); ++k) {
            if (!in_open_group(lay.shapes, k)) continue;
            begin[k] = total;
            total += lay.shapes[k].samples;
        }
        pts.resize(total);
        Scratch sc;
        for (std::size_t k = 0; k < lay.shapes.size(); ++k)
            if (has(k)) sample_shape(lay.shapes[k], k, seed, 0.0, sc, &pts[begin[k]]);
    }

    // Whether shape k's samples are held.
    bool has(std::size_t k) const { return begin[k] != kAbsent; }

    // The held samples of shape k.
    Vec* data(std::size_t k) { return pts.data() + begin[k]; }
    const Vec* data(std::size_t k) const { return pts.data() + begin[k]; }
};

// ---------------------------------------------------------------- open-curve guard
//
// Peel joins two curve ends p, q only if no point lies in the disk with diameter
// pq (otherwise pq is the longest edge of its Delaunay triangle on that side, or
// not a Delaunay edge at all). Every other wrong edge touches an interior sample,
// whose two curve edges are shorter, so checking end pairs is enough. A pair more
// than kFarPair cells apart always holds the whole curve group of the midpoint's
// cell in that disk; nearer pairs are checked on the actual samples.

// Re-draws open curves until no two curve ends see each other across an empty disk.
class EndGuard {
public:
    // A guard over a layout and its held samples; closed shapes start settled.
    EndGuard(Layout& lay, CurveSamples& cs, std::uint64_t seed, Rng& rng)
        : lay_(lay), cs_(cs), seed_(seed), rng_(rng), settled_(lay.shapes.size(), 1) {
        margin_ = 0.5 * lay.spacing;  // covers lattice rounding of the ends and the witness
        for (std::size_t i = 0; i < lay.shapes.size(); ++i) {
            if (is_closed(lay.shapes[i].form)) continue;
            settled_[i] = 0;
            if (lay.shapes[i].plugged) settled_[i + 1] = 0;
        }
    }

    // Settles every open curve, re-drawing its turn and position; closes hopeless ones.
    void run() {
        for (std::size_t i = 0; i < lay_.shapes.size(); ++i) {
            if (settled_[i]) continue;
            for (int attempt = 0; attempt < kAttempts && !shape_ok(i); ++attempt) redraw(i);
            if (!shape_ok(i)) close_group(i);  // not seen in practice; keeps the scene correct
            settled_[i] = 1;
            if (lay_.shapes[i].plugged) settled_[i + 1] = 1;
        }
    }

private:
    static constexpr int kAttempts = 64;

    // Distance from open shape i's centre to the farthest point of it and its plug.
    double group_reach(std::size_t i) const {
        const Shape& s = lay_.shapes[i];
        if (!s.plugged) return s.extent;
        return std::max(s.extent, std::sqrt(norm2(s.plug_at)) + lay_.shapes[i + 1].extent);
    }

    // Gives open shape i (and its plug) a new turn and position in its cell.
    void redraw(std::size_t i) {
        Shape& s = lay_.shapes[i];
        ++lay_.redraws;
        s.centre = cell_middle(lay_, s.cell) + jitter_offset(group_reach(i), kHalfBox * lay_.cell, rng_);
        turn_open(lay_.shapes, i, rng_, lay_.open_dir);
        resample(i);
        if (s.plugged) resample(i + 1);
    }

    // Replaces open shape i by a circle of its length (its plug by a concentric one).
    void close_group(std::size_t i) {
        Shape& s = lay_.shapes[i];
        s.form = Form::circle;
        s.a = s.length / (2.0 * kPi);
        s.extent = s.a;
        resample(i);
        if (s.plugged) {
            Shape& plug = lay_.shapes[i + 1];
            plug.centre = s.centre;
            plug.a = std::min(plug.a, s.a - kGap * lay_.cell);
            plug.extent = plug.a;
            resample(i + 1);
        }
        s.plugged = false;
        ++lay_.closed_fallbacks;
    }

    // Re-samples shape i after a change.
    void resample(std::size_t i) {
        sample_shape(lay_.shapes[i], i, seed_, 0.0, scratch_, cs_.data(i));
    }

    // The two end samples of open shape k.
    std::array<Vec, 2> ends(std::size_t k) const {
        return {cs_.data(k)[0], cs_.data(k)[lay_.shapes[k].samples - 1]};
    }

    // Whether the ends of shape i are safe against its own and settled neighbours' ends.
    bool shape_ok(std::size_t i) const {
        const Shape& s = lay_.shapes[i];
        const std::array<Vec, 2> mine = ends(i);
        if (!witnessed(mine[0], mine[1], i)) return false;
        const auto g = static_cast<std::int64_t>(lay_.grid);
        const auto cx = static_cast<std::int64_t>(s.cell % lay_.grid);
        const auto cy = static_cast<std::int64_t>(s.cell / lay_.grid);
        const double far2 = kFarPair * kFarPair * lay_.cell * lay_.cell;
        for (std::int64_t y = std::max<std::int64_t>(0, cy - 3); y <= std::min(g - 1, cy + 3); ++y) {
            for (std::int64_t x = std::max<std::int64_t>(0, cx - 3); x <= std::min(g - 1, cx + 3); ++x) {
                const auto cell = static_cast<std::size_t>(y * g + x);
                for (std::size_t j = lay_.cell_begin[cell]; j < lay_.cell_begin[cell + 1]; ++j) {
                    if (j == i || is_closed(lay_.shapes[j].form) || !settled_[j]) continue;
                    for (const Vec q : ends(j))
                        for (const Vec p : mine)
                            if (norm2(p - q) < far2 && !witnessed(p, q, i)) return false;
                }
            }
        }
        return true;
    }

    // Whether a sample of a settled shape or of shape i lies well inside the disk with diameter pq.
    bool witnessed(Vec p, Vec q, std::size_t i) const {
        const Vec m = (p + q) * 0.5;
        const double r = std::sqrt(norm2(p - q)) / 2.0 - margin_;
        if (r <= 0.0) return false;
        if (lay_.has_block && block_reaches(m, r)) return true;
        const auto last = static_cast<double>(lay_.grid - 1);
        const auto cell_of = [&](double v) {
            return static_cast<std::size_t>(std::clamp(std::floor(v / lay_.cell), 0.0, last));
        };
        for (std::size_t y = cell_of(m.y - r); y <= cell_of(m.y + r); ++y) {
            for (std::size_t x = cell_of(m.x - r); x <= cell_of(m.x + r); ++x) {
                const std::size_t cell = y * lay_.grid + x;
                for (std::size_t k = lay_.cell_begin[cell]; k < lay_.cell_begin[cell + 1]; ++k)
                    if ((settled_[k] || k == i || (k == i + 1 && lay_.shapes[i].plugged)) && reaches(k, m, r))
                        return true;
            }
        }
        return false;
    }

    // Whether a sample of shape k lies within r of m: exactly for held samples, else
    // on a coarse polyline with a margin of 3 spacings (a sample lies within 3/4 spacing).
    bool reaches(std::size_t k, Vec m, double r) const {
        const Shape& s = lay_.shapes[k];
        const double reach = r + s.extent + 2.0 * lay_.spacing;
        if (norm2(s.centre - m) >= reach * reach) return false;
        if (cs_.has(k)) {
            const Vec* v = cs_.data(k);
            for (std::size_t n = 0; n < s.samples; ++n)
                if (norm2(v[n] - m) < r * r) return true;
            return false;
        }
        const double inner = r - 3.0 * lay_.spacing;
        for (int w = 0; w < kWitness && inner > 0.0; ++w)
            if (norm2(shape_point(s, (w + 0.5) / kWitness) - m) < inner * inner) return true;
        return false;
    }

    // Whether the lattice block comes within r of m (its points are 1/sigma apart).
    bool block_reaches(Vec m, double r) const {
        const Block& bl = lay_.block;
        const Vec near{std::clamp(m.x, bl.lo.x, bl.hi.x), std::clamp(m.y, bl.lo.y, bl.hi.y)};
        const double slack = 1.0 / lay_.sigma;
        return r > slack && norm2(near - m) < (r - slack) * (r - slack);
    }

    Layout& lay_;
    CurveSamples& cs_;
    std::uint64_t seed_;
    Rng& rng_;
    std::vector<char> settled_;
    double margin_ = 0.0;
    Scratch scratch_;
};

// ---------------------------------------------------------------- output

// An open-addressing set of integer points (lattice de-duplication).
class IntPointSet {
public:
    // An empty set with room for the expected number of points.
    explicit IntPointSet(std::size_t expected) {
        std::size_t cap = 16;
        while (cap < expected + expected / 2 + 16) cap *= 2;  // load at most 2/3
        slots_.assign(cap, kEmpty);
        mask_ = cap - 1;
    }

    // Inserts (x, y); false if it was already there.
    bool insert(std::int64_t x, std::int64_t y) {
        const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) |
                                  static_cast<std::uint32_t>(y);
        std::uint64_t h = key;
        for (std::size_t at = splitmix64(h) & mask_;; at = (at + 1) & mask_) {
            if (slots_[at] == key) return false;
            if (slots_[at] == kEmpty) {
                slots_[at] = key;
                return true;
            }
        }
    }

private:
    static constexpr std::uint64_t kEmpty = 0x8000000080000000ull;  // (INT32_MIN, INT32_MIN)
    std::vector<std::uint64_t> slots_;
    std::size_t mask_ = 0;
};

// Writes points at their shuffled ids and collects the truth edges.
class Sink {
public:
    // Room for n points, with a random permutation of their ids.
    Sink(std::size_t n, Rng& shuffle) : order_(n), links_(n, {kNone, kNone}) {
        scene_.points.resize(n);
        std::iota(order_.begin(), order_.end(), PointId{0});
        for (std::size_t i = n; i > 1; --i) std::swap(order_[i - 1], order_[shuffle.below(i)]);
    }

    // Keeps the noise-free position of every point from now on.
    void keep_clean() { scene_.clean.resize(scene_.points.size()); }

    // Stores the next point (clean: its noise-free position, if not p itself); returns its (shuffled) id.
    PointId put(Vec p, const Vec* clean = nullptr) {
        const PointId id = order_[next_++];
        scene_.points[id] = {p.x, p.y};
        if (!scene_.clean.empty()) scene_.clean[id] = clean ? Point{clean->x, clean->y} : Point{p.x, p.y};
        return id;
    }

    // Records a truth edge.
    void link(PointId u, PointId v) {
        const auto [a, b] = std::minmax(u, v);
        auto& slot = links_[a];
        (slot[0] == kNone ? slot[0] : slot[1]) = b;
    }

    // Counts a committed curve.
    void count_curve(const Shape& s) {
        ++(is_closed(s.form) ? scene_.closed_curves : scene_.open_curves);
        if (s.form == Form::figure8) ++scene_.crossings;
    }

    // Points stored so far.
    std::size_t used() const { return next_; }

    // Total points.
    std::size_t size() const { return order_.size(); }

    // The finished scene, truth sorted by (a, b).
    Scene finish() {
        std::size_t edges = 0;
        for (const auto& slot : links_) edges += (slot[0] != kNone) + (slot[1] != kNone);
        scene_.truth.reserve(edges);
        for (std::size_t a = 0; a < links_.size(); ++a) {
            auto slot = links_[a];
            if (slot[1] < slot[0]) std::swap(slot[0], slot[1]);
            for (const PointId b : slot)
                if (b != kNone) scene_.truth.push_back({static_cast<PointId>(a), b});
        }
        return std::move(scene_);
    }

private:
    Scene scene_;
    std::vector<PointId> order_;
    std::vector<std::array<PointId, 2>> links_;
    std::size_t next_ = 0;
};

// Rounds samples to the lattice, dropping those that land on an occupied point.
std::size_t snap_samples(Vec* pts, std::size_t count, double sigma, IntPointSet& taken) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < count; ++i) {
        const Vec q{std::round(pts[i].x * sigma), std::round(pts[i].y * sigma)};
        if (taken.insert(static_cast<std::int64_t>(q.x), static_cast<std::int64_t>(q.y))) pts[kept++] = q;
    }
    return kept;
}

// Writes one curve's samples and its chain of truth edges.
void commit_curve(const Shape& s, const Vec* pts, std::size_t count, Sink& sink, const Vec* clean = nullptr) {
    if (count < min_samples(s)) return;  // collapsed by snapping
    const PointId first = sink.put(pts[0], clean);
    PointId prev = first;
    for (std::size_t i = 1; i < count; ++i) {
        const PointId id = sink.put(pts[i], clean ? clean + i : nullptr);
        sink.link(prev, id);
        prev = id;
    }
    if (is_closed(s.form)) sink.link(prev, first);
    sink.count_curve(s);
}

// Writes the lattice block (all integer points of a k x k square).
void write_block(const Block& bl, Sink& sink, IntPointSet& taken) {
    for (std::int64_t v = 0; v < bl.k; ++v) {
        for (std::int64_t u = 0; u < bl.k; ++u) {
            taken.insert(bl.x0 + u, bl.y0 + v);
            sink.put({static_cast<double>(bl.x0 + u), static_cast<double>(bl.y0 + v)});
        }
    }
}

// Writes every curve: noise-free samples as they are, or re-sampled with noise; snapped for lattice.
void write_curves(const Layout& lay, CurveSamples& cs, const SceneSpec& spec, IntPointSet* taken,
                  Sink& sink) {
    const double noise = spec.noise * lay.spacing;
    Scratch sc;
    std::vector<Vec> own, clean;
    const bool keep_clean = noise > 0.0 && !taken;  // snapping moves (and drops) samples: no clean twin
    if (keep_clean) sink.keep_clean();
    for (std::size_t k = 0; k < lay.shapes.size(); ++k) {
        std::size_t count = lay.shapes[k].samples;
        if (!cs.has(k)) own.resize(count);
        if (keep_clean) clean.resize(count);
        Vec* pts = cs.has(k) ? cs.data(k) : own.data();
        if (noise > 0.0 || !cs.has(k)) sample_shape(lay.shapes[k], k, spec.seed, noise, sc, pts, keep_clean ? clean.data() : nullptr);
        if (taken) count = snap_samples(pts, count, lay.sigma, *taken);
        commit_curve(lay.shapes[k], pts, count, sink, keep_clean ? clean.data() : nullptr);
    }
}

// Fills the remaining ids with uniform outliers (integer and unoccupied for lattice).
void write_outliers(const Layout& lay, Rng& rng, IntPointSet* taken, Sink& sink) {
    if (!taken) {
        while (sink.used() < sink.size()) sink.put({rng.uniform(0.0, lay.side), rng.uniform(0.0, lay.side)});
        return;
    }
    const auto span = static_cast<std::uint64_t>(std::llround(lay.side * lay.sigma)) + 1;
    while (sink.used() < sink.size()) {
        const auto x = static_cast<std::int64_t>(rng.below(span));
        const auto y = static_cast<std::int64_t>(rng.below(span));
        if (taken->insert(x, y)) sink.put({static_cast<double>(x), static_cast<double>(y)});
    }
}

// ---------------------------------------------------------------- spec

// The kind named by a spec, or std::invalid_argument.
Kind parse_kind(const std::string& name) {
    for (std::size_t i = 0; i < kKindNames.size(); ++i)
        if (kKindNames[i] == name) return static_cast<Kind>(i);
    std::string valid;
    for (const auto k : kKindNames) valid += (valid.empty() ? "" : ", ") + std::string(k);
    throw std::invalid_argument("unknown scene kind '" + name + "' (valid kinds: " + valid + ")");
}

// Checks the numeric fields of a spec.
void check_spec(const SceneSpec& spec) {
    if (spec.points >= static_cast<std::size_t>(kNone))
        throw std::invalid_argument("scene points must be below " + std::to_string(kNone) + ", got " +
                                    std::to_string(spec.points));
    if (!(spec.outliers >= 0.0 && spec.outliers < 1.0))
        throw std::invalid_argument("scene outlier fraction must be in [0, 1), got " +
                                    std::to_string(spec.outliers));
    if (!(spec.noise >= 0.0) || !std::isfinite(spec.noise))
        throw std::invalid_argument("scene noise must be finite and >= 0, got " + std::to_string(spec.noise));
}

// The laid-out, allocated and guarded curves of a spec, with their noise-free samples.
std::pair<Layout, CurveSamples> plan_scene(const SceneSpec& spec, Kind kind) {
    const std::size_t n = spec.points;
    const auto outliers =
        std::min(n, static_cast<std::size_t>(std::llround(spec.outliers * static_cast<double>(n))));
    Rng rng(spec.seed, layout_stream);
    Layout lay = make_layout(kind, std::max<std::size_t>(n, 1), n - outliers, rng);
    const auto block_points = static_cast<std::size_t>(lay.block.k * lay.block.k);
    if (block_points > n - outliers) lay.has_block = false;
    allocate(lay, n - outliers - (lay.has_block ? block_points : 0));
    CurveSamples cs(lay, spec.seed);
    EndGuard(lay, cs, spec.seed, rng).run();
    return {std::move(lay), std::move(cs)};
}

}  // namespace

// The names of the scene kinds, in a stable order.
std::vector<std::string_view> scene_kinds() { return {kKindNames.begin(), kKindNames.end()}; }

// Generates a scene: plan the curves, then write block, curves and outliers at shuffled ids.
Scene generate_scene(const SceneSpec& spec) {
    const Kind kind = parse_kind(spec.kind);
    check_spec(spec);
    auto [lay, cs] = plan_scene(spec, kind);
    Rng shuffle(spec.seed, shuffle_stream), outlier_rng(spec.seed, outlier_stream);
    Sink sink(spec.points, shuffle);
    const bool lattice = kind == Kind::lattice;
    IntPointSet taken(lattice ? spec.points : 0);
    if (lattice && lay.has_block) write_block(lay.block, sink, taken);
    write_curves(lay, cs, spec, lattice ? &taken : nullptr, sink);
    cs = CurveSamples{};
    write_outliers(lay, outlier_rng, lattice ? &taken : nullptr, sink);
    return sink.finish();
}

}  // namespace peel::generate
