// Global hull: an octagon of extreme points discards the interior (Akl-Toussaint),
// CGAL triangulates the rest, and the edges facing the infinite vertex are the hull.
#include "engine/triangulate/hull.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "engine/geometry/orientation.hpp"
#include "engine/triangulate/cgal_types.hpp"
#include "engine/triangulate/insert_points.hpp"

namespace peel::detail {
namespace {

// Extreme points in the 8 directions, in counter-clockwise order of their normals.
using Octagon = std::array<Point, 8>;

// Scores of p in the 8 directions: bottom, bottom-right, right, top-right, top, top-left, left, bottom-left.
std::array<double, 8> direction_scores(const Point& p) {
    return {-p.y, p.x - p.y, p.x, p.x + p.y, p.y, p.y - p.x, -p.x, -p.x - p.y};
}

// The extreme points found so far and their scores.
struct Extremes {
    std::array<double, 8> score;
    Octagon at;

    explicit Extremes(const Point& p) : score(direction_scores(p)) { at.fill(p); }
    // Keeps p where it scores higher (the earlier point on a tie).
    void add(const Point& p) {
        const std::array<double, 8> s = direction_scores(p);
        for (int k = 0; k < 8; ++k)
            if (s[k] > score[k]) {
                score[k] = s[k];
                at[k] = p;
            }
    }
    // Takes the other's extremes where they score higher (it comes after).
    void join(const Extremes& other) {
        for (int k = 0; k < 8; ++k)
            if (other.score[k] > score[k]) {
                score[k] = other.score[k];
                at[k] = other.at[k];
            }
    }
};

// The octagon of a point set, in parallel.
Octagon octagon_of(std::span<const Point> xy) {
    return tbb::parallel_reduce(
               tbb::blocked_range<std::size_t>(0, xy.size(), 1 << 16), Extremes(xy[0]),
               [&](const tbb::blocked_range<std::size_t>& r, Extremes e) {
                   for (std::size_t i = r.begin(); i < r.end(); ++i) e.add(xy[i]);
                   return e;
               },
               [](Extremes a, const Extremes& b) {
                   a.join(b);
                   return a;
               })
        .at;
}

// The octagon without repeated vertices; empty when it has no interior.
std::vector<Point> filter_ring(const Octagon& o) {
    std::vector<Point> ring;
    for (const Point& p : o)
        if (ring.empty() || !(p == ring.back())) ring.push_back(p);
    while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
    if (ring.size() < 3) return {};
    for (std::size_t i = 0; i < ring.size(); ++i)
        if (orientation(ring[i], ring[(i + 1) % ring.size()], ring[(i + 2) % ring.size()]) < 0) return {};
    return ring;
}

// The points not strictly inside the ring (all when it is empty), in index
// order: filtered in parallel chunks, joined in chunk order.
std::vector<cgal::IdPoint> hull_candidates(std::span<const Point> xy, const std::vector<Point>& ring) {
    constexpr std::size_t kChunk = 1 << 16;
    const InnerBox box = inner_box(ring);
    std::vector<std::vector<cgal::IdPoint>> chunks((xy.size() + kChunk - 1) / kChunk);
    tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t c) {
        for (std::size_t i = c * kChunk; i < std::min(xy.size(), (c + 1) * kChunk); ++i)
            if (ring.empty() || (!box.contains(xy[i]) && !strictly_inside(ring, xy[i])))
                chunks[c].emplace_back(cgal::Kernel::Point_2(xy[i].x, xy[i].y), static_cast<std::uint32_t>(i));
    });
    std::vector<cgal::IdPoint> candidates;
    for (const auto& chunk : chunks) candidates.insert(candidates.end(), chunk.begin(), chunk.end());
    return candidates;
}

}  // namespace

bool strictly_inside(std::span<const Point> ring, const Point& p) {
    for (std::size_t i = 0; i < ring.size(); ++i)
        if (orientation(ring[i], ring[(i + 1) % ring.size()], p) <= 0) return false;
    return true;
}

std::vector<Point> convex_ring(std::span<const Point> xy) {
    std::vector<Point> sorted(xy.begin(), xy.end());
    std::sort(sorted.begin(), sorted.end(), lex_less);
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    if (sorted.size() < 3) return {};
    std::vector<Point> ring(2 * sorted.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < sorted.size(); ++i) {  // lower chain
        while (k >= 2 && orientation(ring[k - 2], ring[k - 1], sorted[i]) <= 0) --k;
        ring[k++] = sorted[i];
    }
    for (std::size_t i = sorted.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
        while (k >= lower && orientation(ring[k - 2], ring[k - 1], sorted[i]) <= 0) --k;
        ring[k++] = sorted[i];
    }
    ring.resize(k - 1);  // the last point repeats the first
    return ring.size() >= 3 ? ring : std::vector<Point>{};
}

bool strictly_inside_fan(std::span<const Point> ring, const Point& p) {
    const std::size_t n = ring.size();
    if (n < 3 || orientation(ring[0], ring[1], p) <= 0 || orientation(ring[0], ring[n - 1], p) >= 0) return false;
    std::size_t lo = 1, hi = n - 1;  // p is left of ray 0->lo and right of ray 0->hi
    while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        (orientation(ring[0], ring[mid], p) >= 0 ? lo : hi) = mid;
    }
    return orientation(ring[lo], ring[hi], p) > 0;
}

InnerBox inner_box(std::span<const Point> ring) {
    if (ring.size() < 3) return {};
    double cx = 0, cy = 0, lo_x = ring[0].x, hi_x = ring[0].x, lo_y = ring[0].y, hi_y = ring[0].y;
    for (const Point& p : ring) {
        cx += p.x / double(ring.size());
        cy += p.y / double(ring.size());
        lo_x = std::min(lo_x, p.x);
        hi_x = std::max(hi_x, p.x);
        lo_y = std::min(lo_y, p.y);
        hi_y = std::max(hi_y, p.y);
    }
    const double hx = (hi_x - lo_x) / 2, hy = (hi_y - lo_y) / 2;
    if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(hx) || !std::isfinite(hy)) return {};
    // The bounding box's centre when it is inside (a lopsided ring moves the mean off it).
    if (const Point middle{lo_x + hx, lo_y + hy}; strictly_inside(ring, middle)) {
        cx = middle.x;
        cy = middle.y;
    }
    const auto box_at = [&](double t) { return InnerBox{cx - t * hx, cy - t * hy, cx + t * hx, cy + t * hy}; };
    const auto inside = [&](const InnerBox& box) {
        if (!(box.x0 < box.x1 && box.y0 < box.y1)) return false;
        const Point corners[4] = {{box.x0, box.y0}, {box.x1, box.y0}, {box.x1, box.y1}, {box.x0, box.y1}};
        return std::all_of(std::begin(corners), std::end(corners), [&](const Point& c) { return strictly_inside(ring, c); });
    };
    // The largest box of the ring's proportions about that centre (strictly
    // inside the ring) by bisection on its scale: the centre is inside, so a
    // box whose corners are inside stays inside when it shrinks.
    double good = 0, bad = 1;
    for (int step = 0; step < 12; ++step) {
        const double t = (good + bad) / 2;
        (inside(box_at(t)) ? good : bad) = t;
    }
    return good > 0 ? box_at(good) : InnerBox{};
}

std::vector<Point> extreme_points(std::span<const Point> xy) {
    if (xy.empty()) return {};
    const Octagon o = octagon_of(xy);
    return {o.begin(), o.end()};
}

std::vector<Edge> hull_edges_of(std::span<const Point> xy) {
    if (xy.size() < 3) throw NotTileable("fewer than three distinct points");
    std::vector<cgal::IdPoint> candidates = hull_candidates(xy, filter_ring(octagon_of(xy)));
    cgal::Delaunay dt;
    cgal::insert_distinct(dt, candidates);
    if (dt.dimension() < 2) throw NotTileable("all points are collinear");
    std::vector<Edge> edges;  // vertex infos are indices into xy here
    auto f = dt.incident_faces(dt.infinite_vertex()), done = f;
    do {
        edges.push_back(cgal::edge_of(f, f->index(dt.infinite_vertex())));
    } while (++f != done);
    return edges;
}

HullEdges global_hull(const CellBins& bins) { return HullEdges(hull_edges_of(bins.xy)); }

}  // namespace peel::detail
