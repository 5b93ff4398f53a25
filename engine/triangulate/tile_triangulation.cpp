// Incremental Delaunay insertion in flat arrays (see tile_triangulation.hpp).
//
// The predicates are exact: a double evaluation with Shewchuk's first error
// bound decides when it can, CGAL's exact Epick predicates otherwise (the
// orientation is engine/geometry's, the in-circle test is below).
// Cocircular points are decided by the symbolic perturbation of CGAL's
// Triangulation_2::side_of_oriented_circle, written out below: the Delaunay
// triangulation under that perturbation is unique, so a triangulation whose
// every edge passes the perturbed test is the one CGAL builds.
#include "engine/triangulate/tile_triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "engine/geometry/orientation.hpp"

namespace peel::detail {
namespace {

using CgalPoint = CGAL::Epick::Point_2;

CgalPoint as_cgal(const Point& p) { return CgalPoint(p.x, p.y); }

// True when every nonzero |v| is in [2^-250, 2^250]: products of up to four
// of them neither underflow nor overflow, the premise of Shewchuk's bounds.
template <class... Values>
bool in_incircle_range(Values... values) {
    return ((std::fabs(values) == 0 || (std::fabs(values) >= 0x1p-250 && std::fabs(values) <= 0x1p250)) && ...);
}

// The in-circle determinant of d against counterclockwise a, b, c when its
// floating-point sign is certain, else 0. Shewchuk's first error bound (his
// incircle's errboundA); it holds without underflow or overflow, which every
// coordinate difference in [2^-250, 2^250] (or 0) rules out for the degree-4
// terms: checked here unless check_range is false (the caller knows it of all points).
[[gnu::always_inline]] inline double incircle_filtered(const Point& a, const Point& b, const Point& c, const Point& d,
                                                       bool check_range) {
    const double adx = a.x - d.x, ady = a.y - d.y, bdx = b.x - d.x, bdy = b.y - d.y, cdx = c.x - d.x, cdy = c.y - d.y;
    const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy, cdxady = cdx * ady, adxcdy = adx * cdy;
    const double adxbdy = adx * bdy, bdxady = bdx * ady;
    const double alift = adx * adx + ady * ady, blift = bdx * bdx + bdy * bdy, clift = cdx * cdx + cdy * cdy;
    const double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
    const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * alift +
                             (std::fabs(cdxady) + std::fabs(adxcdy)) * blift + (std::fabs(adxbdy) + std::fabs(bdxady)) * clift;
    constexpr double kErrorBound = (10.0 + 96.0 * 0x1p-53) * 0x1p-53;
    if (!(std::fabs(det) > kErrorBound * permanent)) return 0;
    if (check_range && !in_incircle_range(adx, ady, bdx, bdy, cdx, cdy)) return 0;
    return det;
}

// CGAL's exact side of d against the circle through counterclockwise a, b, c,
// with cocircular points decided by CGAL's symbolic perturbation
// (lexicographic order of the four points; Triangulation_2::side_of_oriented_circle).
[[gnu::noinline]] bool perturbed_inside_exact(const Point& a, const Point& b, const Point& c, const Point& d) {
    const CgalPoint p0 = as_cgal(a), p1 = as_cgal(b), p2 = as_cgal(c), p = as_cgal(d);
    const CGAL::Oriented_side side = CGAL::side_of_oriented_circle(p0, p1, p2, p);
    if (side != CGAL::ON_ORIENTED_BOUNDARY) return side == CGAL::ON_POSITIVE_SIDE;
    const CgalPoint* sorted[4] = {&p0, &p1, &p2, &p};
    std::sort(sorted, sorted + 4,
              [](const CgalPoint* u, const CgalPoint* v) { return CGAL::compare_xy(*u, *v) == CGAL::SMALLER; });
    for (int i = 3; i > 0; --i) {
        if (sorted[i] == &p) return false;
        CGAL::Orientation o;
        if (sorted[i] == &p2 && (o = CGAL::orientation(p0, p1, p)) != CGAL::COLLINEAR) return o == CGAL::POSITIVE;
        if (sorted[i] == &p1 && (o = CGAL::orientation(p0, p, p2)) != CGAL::COLLINEAR) return o == CGAL::POSITIVE;
        if (sorted[i] == &p0 && (o = CGAL::orientation(p, p1, p2)) != CGAL::COLLINEAR) return o == CGAL::POSITIVE;
    }
    return false;
}

// True when d lies inside the circle through counterclockwise a, b, c, under
// the perturbation: the filtered sign when certain, else the exact one.
[[gnu::always_inline]] inline bool perturbed_inside(const Point& a, const Point& b, const Point& c, const Point& d,
                                                    bool check_range) {
    const double det = incircle_filtered(a, b, c, d, check_range);
    if (det != 0) return det > 0;
    return perturbed_inside_exact(a, b, c, d);
}

}  // namespace

void TileTriangulation::clear() {
    point_.resize(1);
    info_.resize(1);
    face_.resize(1);
    face_data_.clear();
    collinear_.clear();
    to_check_.clear();
    recent_ = kNoFace;
}

TileTriangulation::VertexIndex TileTriangulation::add_vertex(const Point& p, PointId info) {
    point_.push_back(p);
    info_.push_back(info);
    face_.push_back(kNoFace);
    return static_cast<VertexIndex>(info_.size() - 1);
}

TileTriangulation::VertexIndex TileTriangulation::insert(const Point& p, PointId info) {
    const VertexIndex v = add_vertex(p, info);
    if (faces() == 0) {
        collinear_.push_back(v);
        if (collinear_.size() >= 3 && orientation(collinear_[0], collinear_[1], p) != 0) start_two_dimensions(v);
        return v;
    }
    insert_vertex(v);
    return v;
}

void TileTriangulation::insert_vertex(VertexIndex v) {
    const Location at = locate(point_[v], recent_);
    if (at.where == Where::kEdge) insert_in_edge(v, at.face, at.edge);
    else insert_in_face(v, at.face);
    restore_delaunay(v);
    recent_ = face_[v];
}

// Builds the first triangle from the first two collinear vertices and c, then inserts the rest.
void TileTriangulation::start_two_dimensions(VertexIndex c) {
    VertexIndex a = collinear_[0], b = collinear_[1];
    if (orientation(a, b, point_[c]) < 0) std::swap(a, b);
    const FaceIndex t = new_face(), ab = new_face(), bc = new_face(), ca = new_face();
    set_face(t, a, b, c);
    set_face(ab, b, a, kInfinite);
    set_face(bc, c, b, kInfinite);
    set_face(ca, a, c, kInfinite);
    link(t, 2, ab, 2);
    link(t, 0, bc, 2);
    link(t, 1, ca, 2);
    link(ab, 0, ca, 1);
    link(ab, 1, bc, 0);
    link(bc, 1, ca, 0);
    recent_ = t;
    const std::vector<VertexIndex> rest(collinear_.begin() + 2, collinear_.end() - 1);
    collinear_.clear();
    for (VertexIndex v : rest) insert_vertex(v);
}

TileTriangulation::FaceIndex TileTriangulation::new_face() {
    face_data_.emplace_back();
    return static_cast<FaceIndex>(face_data_.size() - 1);
}

void TileTriangulation::set_face(FaceIndex f, VertexIndex a, VertexIndex b, VertexIndex c) {
    FaceData& d = face_data_[f];
    d.vertex[0] = a;
    d.vertex[1] = b;
    d.vertex[2] = c;
    d.flags = FaceFlags{};
    face_[a] = f;
    face_[b] = f;
    face_[c] = f;
}

// Makes g (a face and its slot) the neighbour across the edge opposite vertex(f, i), and f g's.
void TileTriangulation::link(FaceIndex f, int i, Across g) {
    face_data_[f].across[i] = g;
    face_data_[g >> 2].across[g & 3] = f * 4 + Across(i);
}

int TileTriangulation::orientation(VertexIndex a, VertexIndex b, const Point& p) const {
    return detail::orientation(point_[a], point_[b], p);
}

// Walks from face hint to the face holding p (a ghost face when p is outside
// the hull): a visibility walk, which ends in a Delaunay triangulation. Each
// face after the first is entered across an edge p lies strictly beyond, so
// only its other two edges are tested, both against its apex.
TileTriangulation::Location TileTriangulation::locate(const Point& p, FaceIndex hint) const {
    const FaceIndex first = is_infinite(hint) ? neighbor(hint, index(hint, kInfinite)) : hint;
    int side[3];
    for (int i = 0; i < 3; ++i) {
        side[i] = orientation(vertex(first, ccw(i)), vertex(first, cw(i)), p);
        if (side[i] < 0) return walk(p, first, i);
    }
    return location_in_face(first, side);
}

// Continues a walk out of face f across the edge opposite vertex(f, i), which p lies strictly beyond.
TileTriangulation::Location TileTriangulation::walk(const Point& p, FaceIndex f, int i) const {
    // The edge crossed runs from x to y in f (counterclockwise), so from y to x in the next face.
    const Point* x = &point_[vertex(f, ccw(i))];
    const Point* y = &point_[vertex(f, cw(i))];
    for (;;) {
        const Across to = across(f, i);
        const FaceIndex g = to >> 2;
        const int j = int(to & 3);  // the apex of g, opposite the edge crossed
        const VertexIndex apex = vertex(g, j);
        if (apex == kInfinite) return Location{g, Where::kOutside, 0};
        const Point* a = &point_[apex];
        const int beyond_x_apex = detail::orientation(*x, *a, p);  // the edge opposite ccw(j): from x to the apex
        if (beyond_x_apex < 0) {
            f = g;
            i = ccw(j);
            y = a;
            continue;
        }
        const int beyond_apex_y = detail::orientation(*a, *y, p);  // the edge opposite cw(j): from the apex to y
        if (beyond_apex_y < 0) {
            f = g;
            i = cw(j);
            x = a;
            continue;
        }
        int side[3];
        side[j] = 1;
        side[ccw(j)] = beyond_x_apex;
        side[cw(j)] = beyond_apex_y;
        return location_in_face(g, side);
    }
}

// Where p lies in face f, given its side of each edge (none negative).
TileTriangulation::Location TileTriangulation::location_in_face(FaceIndex f, const int side[3]) {
    const int zeros = (side[0] == 0) + (side[1] == 0) + (side[2] == 0);
    if (zeros > 1) throw std::logic_error("tile triangulation: a point inserted twice");
    if (zeros == 0) return Location{f, Where::kFace, 0};
    return Location{f, Where::kEdge, side[0] == 0 ? 0 : side[1] == 0 ? 1 : 2};
}

// Splits face f (finite, or a ghost whose edge p lies beyond) into three around p.
void TileTriangulation::insert_in_face(VertexIndex p, FaceIndex f) {
    const VertexIndex a = vertex(f, 0), b = vertex(f, 1), c = vertex(f, 2);
    const Across across_a = across(f, 0), across_b = across(f, 1), across_c = across(f, 2);
    const FaceIndex g = new_face(), h = new_face();
    set_face(f, a, b, p);
    set_face(g, b, c, p);
    set_face(h, c, a, p);
    link(f, 2, across_c);
    link(g, 2, across_a);
    link(h, 2, across_b);
    link(f, 0, g, 1);
    link(f, 1, h, 0);
    link(g, 0, h, 1);
    to_check_.insert(to_check_.end(), {f, g, h});
}

// Splits the edge opposite vertex(f, i), on which p lies, and the faces on both sides.
void TileTriangulation::insert_in_edge(VertexIndex p, FaceIndex f, int i) {
    const FaceIndex g = neighbor(f, i);
    const int j = int(across(f, i) & 3);
    const VertexIndex a = vertex(f, i), b = vertex(f, ccw(i)), c = vertex(f, cw(i)), d = vertex(g, j);
    const Across across_fb = across(f, ccw(i)), across_fc = across(f, cw(i));
    const Across across_gc = across(g, ccw(j)), across_gb = across(g, cw(j));
    const FaceIndex f2 = new_face(), g2 = new_face();
    set_face(f, p, a, b);
    set_face(f2, p, c, a);
    set_face(g, p, b, d);
    set_face(g2, p, d, c);
    link(f, 0, across_fc);
    link(f2, 0, across_fb);
    link(g, 0, across_gc);
    link(g2, 0, across_gb);
    link(f, 1, g, 2);
    link(f, 2, f2, 1);
    link(g, 1, g2, 2);
    link(f2, 2, g2, 1);
    to_check_.insert(to_check_.end(), {f, f2, g, g2});
}

// Flips the edges opposite p until every face around p is Delaunay (Lawson).
void TileTriangulation::restore_delaunay(VertexIndex p) {
    while (!to_check_.empty()) {
        const FaceIndex f = to_check_.back();
        to_check_.pop_back();
        const int i = index(f, p);
        if (must_flip(f, i)) flip(f, i);
    }
}

// True when the edge opposite p = vertex(f, i) is not Delaunay: the far vertex
// is in f's perturbed circumcircle, or, for a ghost f, p sees the neighbouring
// ghost's hull edge strictly from outside.
bool TileTriangulation::must_flip(FaceIndex f, int i) const {
    const FaceIndex g = neighbor(f, i);
    const VertexIndex q = vertex(g, int(across(f, i) & 3));
    if (!is_infinite(f)) {
        if (q == kInfinite) return false;
        return perturbed_inside(point_[vertex(g, 0)], point_[vertex(g, 1)], point_[vertex(g, 2)], point_[vertex(f, i)],
                                !safe_range_);
    }
    const int k = index(g, kInfinite);
    return orientation(vertex(g, ccw(k)), vertex(g, cw(k)), point_[vertex(f, i)]) > 0;
}

// Replaces the edge opposite p = vertex(f, i) by the edge from p to the far vertex.
void TileTriangulation::flip(FaceIndex f, int i) {
    const FaceIndex g = neighbor(f, i);
    const int j = int(across(f, i) & 3);
    const VertexIndex p = vertex(f, i), x = vertex(f, ccw(i)), y = vertex(f, cw(i)), q = vertex(g, j);
    const Across across_fx = across(f, ccw(i)), across_fy = across(f, cw(i));
    const Across across_gy = across(g, ccw(j)), across_gx = across(g, cw(j));
    set_face(f, p, x, q);
    set_face(g, p, q, y);
    link(f, 0, across_gy);
    link(f, 2, across_fy);
    link(g, 0, across_gx);
    link(g, 1, across_fx);
    link(f, 1, g, 2);
    to_check_.push_back(f);
    to_check_.push_back(g);
}

bool TileTriangulation::inside_circumcircle(FaceIndex f, const Point& s) const {
    return perturbed_inside(point_[vertex(f, 0)], point_[vertex(f, 1)], point_[vertex(f, 2)], s, !safe_range_);
}

void TileTriangulation::verify() const {
    const auto fail = [](const std::string& what, FaceIndex f) {
        throw std::logic_error("tile triangulation: " + what + " at face " + std::to_string(f));
    };
    if (dimension() < 2) return;
    if (faces() != 2 * vertices() - 2) fail("face count is not 2 V - 2", 0);
    for (FaceIndex f = 0; f < faces(); ++f) {
        for (int i = 0; i < 3; ++i) {
            const FaceIndex g = neighbor(f, i);
            if (g >= faces()) fail("missing neighbour", f);
            const int j = int(across(f, i) & 3);
            const VertexIndex q = vertex(g, j);
            if (across(g, j) != f * 4 + Across(i) || q == vertex(f, ccw(i)) || q == vertex(f, cw(i)))
                fail("neighbours disagree", f);
            if (vertex(g, ccw(j)) != vertex(f, cw(i)) || vertex(g, cw(j)) != vertex(f, ccw(i)))
                fail("neighbours do not share the edge", f);
            if (is_infinite(f)) continue;
            if (q != kInfinite &&
                perturbed_inside(point_[vertex(f, 0)], point_[vertex(f, 1)], point_[vertex(f, 2)], point_[q], true))
                fail("edge not Delaunay", f);
        }
        if (!is_infinite(f) && orientation(vertex(f, 0), vertex(f, 1), point_[vertex(f, 2)]) <= 0)
            fail("face not counterclockwise", f);
        if (is_infinite(f)) {
            const int k = index(f, kInfinite);
            const VertexIndex x = vertex(f, ccw(k)), y = vertex(f, cw(k));
            const Across next = across(f, ccw(k));  // across the edge from y to the infinite vertex
            const VertexIndex w = vertex(next >> 2, int(next & 3));
            if (orientation(x, y, point_[w]) > 0) fail("hull not convex", f);
        }
    }
    for (VertexIndex v = 1; v <= vertices(); ++v)
        if (face_[v] >= faces() || (vertex(face_[v], 0) != v && vertex(face_[v], 1) != v && vertex(face_[v], 2) != v))
            fail("vertex without its face", face_[v]);
}

}  // namespace peel::detail
