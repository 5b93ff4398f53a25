// Refinement: resample each coarse curve and pull every vertex onto the band's middle.
#include "engine/noise/refine.hpp"

#include <algorithm>
#include <array>
#include <utility>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "engine/geometry/edge_order.hpp"
#include "engine/noise/point_index.hpp"

namespace peel::detail {
namespace {

// Where no input point lies within μ, the mean is taken over 2 μ, then up to this many μ.
constexpr double kMaxReach = 4.0;

// The fit's windows: Gaussians of these σ (in μ) along the curve, cut at
// kFitReach σ; a window needs a weight of kFitMinWeight; kFitAgreement: see fitted().
constexpr std::array<double, 6> kFitSigmas{0.75, 0.75 * 1.4142135623730951, 1.5,
                                           1.5 * 1.4142135623730951, 3.0, 3.0 * 1.4142135623730951};
constexpr double kFitReach = 2.5;
// The first kFitBaseWindows windows always take part; a wider one only while
// its σ is at most kFitMaxSpacings median spacings. A thin band's μ is a few
// spacings and its windows need more of them to average enough points; a
// thick band's μ is many, and windows that wide lose its bends (half-width 4:
// median Hausdorff 2.2 spacings with three windows, 2.8 with six).
constexpr std::size_t kFitBaseWindows = 3;
constexpr double kFitMaxSpacings = 9.5;
constexpr double kFitMinWeight = 6.0;
constexpr double kFitAgreement = 2.0;

// Vertices a coarse edge from a to b becomes: kRefineSubdivision, or more on
// an edge longer than kRefineSubdivision μ / 2, so that no refined edge is longer than μ / 2.
std::size_t pieces(const Point& a, const Point& b, double mu) {
    const double steps = std::ceil(std::hypot(b.x - a.x, b.y - a.y) * double(kRefineSubdivision) / mu);
    return std::isfinite(steps) && steps > double(kRefineSubdivision) ? static_cast<std::size_t>(steps)
                                                                      : kRefineSubdivision;
}

// The number of refined vertices of a coarse curve.
std::size_t resampled_count(std::span<const Point> points, std::span<const PointId> ids, bool closed, double mu) {
    const std::size_t n = ids.size(), edges = closed ? n : n - 1;
    std::size_t count = closed ? 0 : 1;
    for (std::size_t i = 0; i < edges; ++i) count += pieces(points[ids[i]], points[ids[(i + 1) % n]], mu);
    return count;
}

// The curve's vertices resampled: pieces() points per coarse edge (a closed
// curve's closing edge included), starting at each coarse vertex.
std::vector<Point> resampled(std::span<const Point> points, std::span<const PointId> ids, bool closed, double mu) {
    std::vector<Point> out;
    const std::size_t n = ids.size(), edges = closed ? n : n - 1;
    for (std::size_t i = 0; i < edges; ++i) {
        const Point& a = points[ids[i]];
        const Point& b = points[ids[(i + 1) % n]];
        const std::size_t m = pieces(a, b, mu);
        for (std::size_t k = 0; k < m; ++k) {
            const double t = double(k) / double(m);
            out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
        }
    }
    if (!closed) out.push_back(points[ids.back()]);
    return out;
}

// The unit normal at vertex i of a resampled curve, from the vertices
// kRefineSubdivision steps before and after it (about a coarse edge each way,
// so that a coarse vertex where the centres' polygon folds back gets the
// band's direction, not the fold's; an open curve's ends take what there is);
// (0, 0) where those vertices coincide.
Point normal_at(std::span<const Point> curve, std::size_t i, bool closed) {
    const std::size_t n = curve.size(), k = std::min(kRefineSubdivision, (n - 1) / 2 + 1);
    const Point& before = closed ? curve[(i + n - k) % n] : curve[i < k ? 0 : i - k];
    const Point& after = closed ? curve[(i + k) % n] : curve[std::min(n - 1, i + k)];
    const double tx = after.x - before.x, ty = after.y - before.y, length = std::hypot(tx, ty);
    if (!(length > 0.0) || !std::isfinite(length)) return {0.0, 0.0};
    return {-ty / length, tx / length};
}

// q moved along normal to the mean of the indexed points within mu of it
// (within 2 mu, 4 mu where none is: a long coarse chord lies off the band),
// summed in index order; q itself when none is within 4 mu.
Point pulled(const PointIndex& index, std::span<const Point> indexed, const Point& q, const Point& normal, double mu,
             std::vector<std::uint32_t>& near) {
    near.clear();
    for (double reach = mu; near.empty() && reach <= kMaxReach * mu; reach *= 2) index.within(q, reach * reach, near);
    if (near.empty()) return q;
    std::sort(near.begin(), near.end());
    double offset = 0.0;
    for (std::uint32_t k : near) offset += (indexed[k].x - q.x) * normal.x + (indexed[k].y - q.y) * normal.y;
    offset /= double(near.size());
    return {q.x + offset * normal.x, q.y + offset * normal.y};
}

// The weighted least-squares fit of the offset across the curve, o = a + b s + c s²,
// over points at distance s along and o across (s in units of the window's σ).
struct QuadraticFit {
    double m[5] = {0, 0, 0, 0, 0}, r[3] = {0, 0, 0};  // m[k] = Σ w s^k, r[k] = Σ w s^k o
    double w2 = 0.0, o2 = 0.0;                         // Σ w², Σ w o²

    void add(double s, double o, double w) {
        double sk = w;
        for (int j = 0; j < 5; ++j, sk *= s) {
            m[j] += sk;
            if (j < 3) r[j] += sk * o;
        }
        w2 += w * w;
        o2 += w * o * o;
    }

    // The intercept a and its variance (Var β ≈ Σw²/Σw · RSS/Σw · M⁻¹, M the normal matrix).
    std::pair<double, double> offset() const {
        const double det = det3(m[0], m[1], m[2], m[1], m[2], m[3], m[2], m[3], m[4]);
        const double mean = r[0] / m[0];
        if (!(std::abs(det) > 1e-9 * m[0] * m[2] * m[4])) return {mean, (o2 / m[0] - mean * mean) * w2 / (m[0] * m[0])};
        const double a = det3(r[0], m[1], m[2], r[1], m[2], m[3], r[2], m[3], m[4]) / det;
        const double b = det3(m[0], r[0], m[2], m[1], r[1], m[3], m[2], r[2], m[4]) / det;
        const double c = det3(m[0], m[1], r[0], m[1], m[2], r[1], m[2], m[3], r[2]) / det;
        const double rss = std::max(0.0, o2 - (a * r[0] + b * r[1] + c * r[2]));
        return {a, (w2 / m[0]) * (rss / m[0]) * (m[2] * m[4] - m[3] * m[3]) / det};
    }

private:
    static double det3(double a, double b, double c, double d, double e, double f, double g, double h, double i) {
        return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    }
};

// The fit's windows at one μ: the first `count` of kFitSigmas.
struct FitWindows {
    double mu = 0.0;
    std::size_t count = kFitBaseWindows;

    // The windows for μ and the input's median spacing (0: unknown, the base windows).
    FitWindows(double mu_, double spacing) : mu(mu_) {
        while (count < kFitSigmas.size() && kFitSigmas[count] * mu <= kFitMaxSpacings * spacing) ++count;
    }

    // How far fitted() looks from a vertex: the widest window's cut.
    double reach() const { return kFitReach * kFitSigmas[count - 1] * mu; }
};

// The vertices fitted() moves at once from one index query: a run of
// consecutive vertices of a curve, which lie within about 2 μ of each other.
constexpr std::size_t kFitBlock = 8;

// The ascending indices of the indexed points within windows.reach() of some
// vertex of block: one query around its middle vertex, wide enough for all
// (fitted() then keeps each vertex's own disc, the set one query each gives).
void nearby_points(const PointIndex& index, std::span<const Point> block, const FitWindows& windows,
                   std::vector<std::uint32_t>& out) {
    const Point& middle = block[block.size() / 2];
    double extent = 0.0;
    for (const Point& p : block) extent = std::max(extent, std::sqrt(squared_length(middle, p)));
    const double reach = (windows.reach() + extent) * (1.0 + 1e-9) + 1e-300;  // rounding: never narrower than the discs
    out.clear();
    index.within(middle, reach * reach, out);
    std::sort(out.begin(), out.end());
}

// q moved along normal onto a local quadratic fit of the band's middle: the
// input points within μ of q across the curve, weighted by a Gaussian of their
// distance along it, give the offset across as a + b s + c s² of the distance s
// along; q moves by a. The window is chosen per vertex (Lepski's rule): the
// widest of the windows whose a lies within kFitAgreement standard errors of
// every narrower window's a, so that a straight stretch averages many points
// and a bend keeps the window that still follows it. Where no window holds
// enough points: the mean of pulled().
// candidates: ascending indices of indexed points, among them every one within
// windows.reach() of q (see nearby_points).
Point fitted(const PointIndex& index, std::span<const Point> indexed, std::span<const std::uint32_t> candidates,
             const Point& q, const Point& normal, const FitWindows& windows, std::vector<std::uint32_t>& near) {
    if (normal.x == 0.0 && normal.y == 0.0) return q;
    const Point tangent{normal.y, -normal.x};
    const double mu = windows.mu, reach = windows.reach();
    const std::size_t count = windows.count;
    std::array<QuadraticFit, kFitSigmas.size()> fits;
    for (std::uint32_t k : candidates) {
        if (squared_length(q, indexed[k]) > reach * reach) continue;  // the disc test of PointIndex::within
        const double dx = indexed[k].x - q.x, dy = indexed[k].y - q.y;
        const double o = (dx * normal.x + dy * normal.y) / mu;
        if (std::abs(o) > 1.0) continue;
        const double along = (dx * tangent.x + dy * tangent.y) / mu;
        // Each window's σ is √2 times the last: its weight is the square root of the last one's.
        double w = std::exp(-0.5 * (along / kFitSigmas[0]) * (along / kFitSigmas[0]));
        for (std::size_t j = 0; j < count; ++j) {
            if (j > 0) w = std::sqrt(w);
            const double s = along / kFitSigmas[j];
            if (std::abs(s) <= kFitReach) fits[j].add(s, o, w);
        }
    }
    std::optional<double> chosen;
    std::array<std::pair<double, double>, kFitSigmas.size()> estimates;
    for (std::size_t j = 0; j < count; ++j) {
        if (fits[j].m[0] < kFitMinWeight) continue;
        estimates[j] = fits[j].offset();
        const double a = estimates[j].first;
        if (!std::isfinite(a) || std::abs(a) > 1.0) break;
        bool agrees = true;
        for (std::size_t i = 0; i < j && agrees; ++i)
            if (fits[i].m[0] >= kFitMinWeight)
                agrees = std::abs(a - estimates[i].first) <= kFitAgreement * std::sqrt(std::max(0.0, estimates[i].second));
        if (!agrees) break;
        chosen = a;
    }
    if (!chosen) return pulled(index, indexed, q, normal, mu, near);
    return {q.x + *chosen * mu * normal.x, q.y + *chosen * mu * normal.y};
}

// The coarse curves resampled (pieces() vertices per coarse edge), with their
// kinds, nesting and order; a curve of one vertex stays that vertex.
RefinedCurves resampled_curves(std::span<const Point> points, const Curves& coarse, double mu) {
    RefinedCurves refined;
    refined.curves.info = coarse.info;
    std::size_t total = 0;
    for (std::size_t c = 0; c < coarse.size(); ++c) {
        CurveInfo& info = refined.curves.info[c];
        info.first = total;
        info.count = info.count < 2 ? 1 : resampled_count(points, coarse.vertices(c), info.kind == CurveKind::closed, mu);
        total += info.count;
    }
    refined.points.resize(total);
    refined.curves.ids.resize(total);
    for (std::size_t i = 0; i < total; ++i) refined.curves.ids[i] = static_cast<PointId>(i);
    tbb::parallel_for(std::size_t{0}, coarse.size(), [&](std::size_t c) {
        const CurveInfo& info = refined.curves.info[c];
        const auto at = refined.points.begin() + std::ptrdiff_t(info.first);
        if (coarse.info[c].count < 2) {
            *at = points[coarse.vertices(c).front()];
            return;
        }
        const std::vector<Point> curve = resampled(points, coarse.vertices(c), info.kind == CurveKind::closed, mu);
        std::copy(curve.begin(), curve.end(), at);
    });
    return refined;
}

// kFitBlock consecutive vertices of one refined curve: the unit of work of
// both passes, so that a long curve spreads over every thread.
struct VertexRun {
    std::size_t start = 0, count = 0;  // the curve's vertices in the flat array
    std::size_t first = 0, last = 0;   // the run, as indices into the curve
    bool closed = false;

    // The run's curve within a flat array of every curve's vertices.
    std::span<const Point> curve(std::span<const Point> all) const { return all.subspan(start, count); }
};

// The runs of every curve of two vertices or more, in curve order.
std::vector<VertexRun> vertex_runs(const Curves& curves) {
    std::vector<VertexRun> runs;
    for (const CurveInfo& info : curves.info) {
        if (info.count < 2) continue;
        for (std::size_t first = 0; first < info.count; first += kFitBlock)
            runs.push_back({info.first, info.count, first, std::min(info.count, first + kFitBlock),
                            info.kind == CurveKind::closed});
    }
    return runs;
}

}  // namespace

RefinedCurves refine_curves(std::span<const Point> points, std::span<const PointId> vertices, const Curves& coarse,
                            double mu, double spacing) {
    std::vector<Point> indexed(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) indexed[i] = points[vertices[i]];
    const FitWindows windows(mu, spacing);
    const PointIndex index(indexed, mu);  // cells of side μ: the mean's first disc
    const PointIndex wide(indexed, windows.reach());  // cells of a fit's reach: the blocks' queries
    RefinedCurves refined = resampled_curves(points, coarse, mu);
    const std::vector<VertexRun> runs = vertex_runs(refined.curves);
    std::vector<Point> pulled_points(refined.points.size());
    tbb::enumerable_thread_specific<std::vector<std::uint32_t>> scratch, candidate_scratch;
    // The first pass moves every vertex by the mean; the second fits, with the normals of the first's curve.
    tbb::parallel_for(std::size_t{0}, runs.size(), [&](std::size_t k) {
        const VertexRun& run = runs[k];
        const std::span<const Point> curve = run.curve(refined.points);
        for (std::size_t i = run.first; i < run.last; ++i)
            pulled_points[run.start + i] = pulled(index, indexed, curve[i], normal_at(curve, i, run.closed), mu, scratch.local());
    });
    tbb::parallel_for(std::size_t{0}, runs.size(), [&](std::size_t k) {
        const VertexRun& run = runs[k];
        const std::span<const Point> curve = run.curve(pulled_points);
        std::vector<std::uint32_t>& candidates = candidate_scratch.local();
        nearby_points(wide, curve.subspan(run.first, run.last - run.first), windows, candidates);
        for (std::size_t i = run.first; i < run.last; ++i)
            refined.points[run.start + i] =
                fitted(index, indexed, candidates, curve[i], normal_at(curve, i, run.closed), windows, scratch.local());
    });
    return refined;
}

}  // namespace peel::detail
