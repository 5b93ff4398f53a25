// The curve forms and their measure (see shapes.hpp).
#include "shapes.hpp"

#include <algorithm>
#include <cmath>

namespace peel::generate::detail {
namespace {

constexpr int kMeasure = 128;  // polyline segments per shape when measuring

}  // namespace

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

}  // namespace peel::generate::detail
