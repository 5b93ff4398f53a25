// The curves of a scene: parametric forms (circle, ellipse, blob, C-arc, spiral,
// figure-eight), rotated and placed, with their arc length and extent.
#pragma once

#include <cstddef>
#include <numbers>
#include <vector>

namespace peel::generate::detail {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfBox = 0.45;  // shapes stay within +-0.45 cell of the centre
constexpr double kGap = 0.06;      // gap between nested curves, in cells

// A plane vector.
struct Vec {
    double x = 0.0;
    double y = 0.0;
};

// Vector sum, difference and scaling.
inline Vec operator+(Vec p, Vec q) { return {p.x + q.x, p.y + q.y}; }
inline Vec operator-(Vec p, Vec q) { return {p.x - q.x, p.y - q.y}; }
inline Vec operator*(Vec p, double k) { return {p.x * k, p.y * k}; }

// Squared length.
inline double norm2(Vec p) { return p.x * p.x + p.y * p.y; }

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
inline bool is_closed(Form form) { return form != Form::arc && form != Form::spiral; }

// Fewest samples a curve needs.
inline std::size_t min_samples(const Shape& s) { return is_closed(s.form) ? 3 : 2; }

// The point of the curve at parameter t in [0, 1], before rotation and placement.
Vec local_point(const Shape& s, double t);

// Rotates a local vector by the shape's rotation.
inline Vec rotate(const Shape& s, Vec p) { return {s.cos_r * p.x - s.sin_r * p.y, s.sin_r * p.x + s.cos_r * p.y}; }

// Rotates and translates a local point into the scene.
inline Vec place(const Shape& s, Vec p) { return s.centre + rotate(s, p); }

// The scene point of the curve at parameter t.
Vec shape_point(const Shape& s, double t);

// Fills a local polyline of the given segments and its cumulative arc length.
void trace(const Shape& s, int segments, std::vector<Vec>& verts, std::vector<double>& cum);

// Sets the length and extent of a shape from its polyline.
void measure(Shape& s, std::vector<Vec>& verts, std::vector<double>& cum);

}  // namespace peel::generate::detail
