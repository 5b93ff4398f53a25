// Refinement: resample each coarse curve and pull every vertex onto the band's middle.
#include "engine/noise/refine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "engine/noise/point_index.hpp"

namespace peel {
namespace {

// The curve's vertices resampled: kRefineSubdivision points per coarse edge
// (a closed curve's closing edge included), starting at each coarse vertex.
std::vector<Point> resampled(std::span<const Point> points, std::span<const PointId> ids, bool closed) {
    std::vector<Point> out;
    const std::size_t n = ids.size(), edges = closed ? n : n - 1;
    out.reserve(edges * kRefineSubdivision + 1);
    for (std::size_t i = 0; i < edges; ++i) {
        const Point& a = points[ids[i]];
        const Point& b = points[ids[(i + 1) % n]];
        for (std::size_t k = 0; k < kRefineSubdivision; ++k) {
            const double t = double(k) / double(kRefineSubdivision);
            out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
        }
    }
    if (!closed) out.push_back(points[ids.back()]);
    return out;
}

// The unit normal at vertex i of a resampled curve (from its neighbours; an
// open curve's ends use their one edge); (0, 0) where the neighbours coincide.
Point normal_at(std::span<const Point> curve, std::size_t i, bool closed) {
    const std::size_t n = curve.size();
    const Point& before = closed ? curve[(i + n - 1) % n] : curve[i == 0 ? 0 : i - 1];
    const Point& after = closed ? curve[(i + 1) % n] : curve[i + 1 == n ? i : i + 1];
    const double tx = after.x - before.x, ty = after.y - before.y, length = std::hypot(tx, ty);
    if (!(length > 0.0) || !std::isfinite(length)) return {0.0, 0.0};
    return {-ty / length, tx / length};
}

// q moved along normal to the mean of the indexed points within mu of it,
// summed in index order; q itself when none is.
Point pulled(const PointIndex& index, std::span<const Point> indexed, const Point& q, const Point& normal, double mu,
             std::vector<std::uint32_t>& near) {
    near.clear();
    index.within(q, mu * mu, near);
    if (near.empty()) return q;
    std::sort(near.begin(), near.end());
    double offset = 0.0;
    for (std::uint32_t k : near) offset += (indexed[k].x - q.x) * normal.x + (indexed[k].y - q.y) * normal.y;
    offset /= double(near.size());
    return {q.x + offset * normal.x, q.y + offset * normal.y};
}

}  // namespace

RefinedCurves refine_curves(std::span<const Point> points, std::span<const PointId> vertices, const Curves& coarse,
                            double mu) {
    std::vector<Point> indexed(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) indexed[i] = points[vertices[i]];
    const PointIndex index(indexed);
    RefinedCurves refined;
    refined.curves.info = coarse.info;
    std::size_t total = 0;
    for (CurveInfo& info : refined.curves.info) {
        const bool closed = info.kind == CurveKind::closed;
        const std::size_t edges = closed ? info.count : info.count - 1;
        info.first = total;
        info.count = edges * kRefineSubdivision + (closed ? 0 : 1);
        total += info.count;
    }
    refined.points.resize(total);
    refined.curves.ids.resize(total);
    for (std::size_t i = 0; i < total; ++i) refined.curves.ids[i] = static_cast<PointId>(i);
    tbb::enumerable_thread_specific<std::vector<std::uint32_t>> scratch;
    tbb::parallel_for(std::size_t{0}, coarse.size(), [&](std::size_t c) {
        const bool closed = coarse.info[c].kind == CurveKind::closed;
        if (coarse.info[c].count < 2) {
            refined.points[refined.curves.info[c].first] = points[coarse.vertices(c).front()];
            return;
        }
        const std::vector<Point> curve = resampled(points, coarse.vertices(c), closed);
        Point* out = refined.points.data() + refined.curves.info[c].first;
        std::vector<std::uint32_t>& near = scratch.local();
        for (std::size_t i = 0; i < curve.size(); ++i)
            out[i] = pulled(index, indexed, curve[i], normal_at(curve, i, closed), mu, near);
    });
    return refined;
}

}  // namespace peel
