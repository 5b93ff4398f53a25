// Keeps finished curves on disk, nests the closed ones band by band in x,
// and hands them out in the in-memory order.
//
// As in nest_closed_curves, each closed curve's lex-smallest vertex v asks
// for the curve edge directly below it among those active there
// (lo < v < hi in (x, y) order): v is inside that edge's curve when its
// interior is above the edge, and otherwise shares its parent. Edges are kept
// in the band of their lo end; a band's queries look among its edges and
// those of earlier bands that reach into it (carried from band to band), by
// the same column buckets as in memory.
#include "engine/stream/curve_store.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include <tbb/parallel_sort.h>

#include "engine/curves/columns.hpp"
#include "engine/geometry/orientation.hpp"

namespace peel::detail::stream {
namespace {

constexpr std::size_t kSliceIds = std::size_t{1} << 20;          // isolated points: ids a list
constexpr std::size_t kBufferBytes = std::size_t{8} << 20;       // curve bytes buffered before a write
constexpr std::size_t kListBufferBytes = std::size_t{32} << 20;  // all page buffers of a record store

// Records a page for `lists` lists of records of `bytes` bytes within kListBufferBytes.
std::size_t page_records(std::size_t lists, std::size_t bytes) {
    return std::clamp<std::size_t>(kListBufferBytes / std::max<std::size_t>(1, lists) / bytes, 64, 4096);
}

}  // namespace

CurveStore::CurveStore(const std::string& folder, std::vector<double> band_cuts, std::size_t points)
    : cuts_(std::move(band_cuts)),
      curves_(folder),
      bands_(folder, cuts_.size() + 1, page_records(cuts_.size() + 1, sizeof(NestRecord))),
      isolated_lists_(folder, points / kSliceIds + 1, page_records(points / kSliceIds + 1, sizeof(SpilledPoint))) {}

std::size_t CurveStore::band_of(double x) const {
    return static_cast<std::size_t>(std::upper_bound(cuts_.begin(), cuts_.end(), x) - cuts_.begin());
}

void CurveStore::add_curve(CurveKind kind, std::span<PointId> ids, std::span<Point> xy) {
    const std::size_t n = ids.size();
    if (kind == CurveKind::closed) {
        const auto first = std::min_element(xy.begin(), xy.end(), lex_less) - xy.begin();
        std::rotate(ids.begin(), ids.begin() + first, ids.end());
        std::rotate(xy.begin(), xy.begin() + first, xy.end());
    } else if (lex_less(xy.back(), xy.front())) {
        std::reverse(ids.begin(), ids.end());
        std::reverse(xy.begin(), xy.end());
    }
    Entry e{xy[0], curves_.size() + buffer_.size(), static_cast<std::uint32_t>(n), kNone, false};
    if (kind == CurveKind::closed) {
        e.closed = static_cast<std::uint32_t>(closed_count_++);
        e.ccw = orientation(xy.back(), xy[0], xy[1]) > 0;
        bands_.add(band_of(xy[0].x), NestRecord{xy[0], xy[0], e.closed, 1, 0});
        for (std::size_t i = 0; i < n; ++i) {
            const Point &from = xy[i], &to = xy[(i + 1) % n];
            const bool rightward = lex_less(from, to);
            const Point &lo = rightward ? from : to, &hi = rightward ? to : from;
            bands_.add(band_of(lo.x), NestRecord{lo, hi, e.closed, 0, static_cast<std::uint8_t>(rightward == e.ccw)});
        }
    }
    index_.push_back(e);
    const auto put = [&](const void* data, std::size_t bytes) {
        const auto* p = static_cast<const char*>(data);
        buffer_.insert(buffer_.end(), p, p + bytes);
    };
    put(ids.data(), n * sizeof(PointId));
    put(xy.data(), n * sizeof(Point));
    if (buffer_.size() >= kBufferBytes) flush();
}

void CurveStore::add_isolated(PointId id, const Point& xy) {
    isolated_lists_.add(id / kSliceIds, SpilledPoint{xy, id});
    ++isolated_;
}

void CurveStore::flush() {
    if (!buffer_.empty()) curves_.append(buffer_.data(), buffer_.size());
    buffer_.clear();
}

void CurveStore::nest() {
    flush();
    parent_.assign(closed_count_, kNone);
    depth_.assign(closed_count_, 0);
    std::vector<NestRecord> carried;  // edges of earlier bands that reach into this one
    for (std::size_t band = 0; band < bands_.lists(); ++band) {
        std::vector<NestRecord> edges = std::move(carried), queries;
        for (const NestRecord& r : bands_.read(band)) (r.query ? queries : edges).push_back(r);
        if (!queries.empty()) nest_band(edges, queries);
        carried.clear();
        for (const NestRecord& e : edges)
            if (band_of(e.b.x) > band) carried.push_back(e);
    }
    holes_ = static_cast<std::size_t>(std::count_if(depth_.begin(), depth_.end(), [](int d) { return d % 2 != 0; }));
    order_.resize(index_.size());
    std::iota(order_.begin(), order_.end(), std::uint32_t{0});
    tbb::parallel_sort(order_.begin(), order_.end(), [&](std::uint32_t l, std::uint32_t r) {
        const bool l_closed = index_[l].closed != kNone, r_closed = index_[r].closed != kNone;
        if (l_closed != r_closed) return l_closed;
        return lex_less(index_[l].first, index_[r].first);
    });
}

void CurveStore::nest_band(const std::vector<NestRecord>& edges, std::vector<NestRecord>& queries) {
    tbb::parallel_sort(queries.begin(), queries.end(),
                       [](const NestRecord& l, const NestRecord& r) { return lex_less(l.a, r.a); });
    const auto ends = [&](std::size_t i) { return std::pair<const Point&, const Point&>{edges[i].a, edges[i].b}; };
    const EdgeColumns columns(edges.size(), ends, queries.size());
    std::vector<std::uint32_t> below(queries.size());
    tbb::parallel_for(std::size_t{0}, queries.size(), [&](std::size_t q) { below[q] = columns.below(queries[q].a); });
    // In (x, y) order: the curve of the edge below starts earlier, so its parent is known.
    for (std::size_t q = 0; q < queries.size(); ++q) {
        if (below[q] == kNoEdge) continue;  // nothing below: depth 0
        const NestRecord& e = edges[below[q]];
        parent_[queries[q].curve] = e.above ? e.curve : parent_[e.curve];
        depth_[queries[q].curve] = depth_[e.curve] + (e.above ? 1 : 0);
    }
}

void CurveStore::read(const Entry& e, std::vector<PointId>& ids, std::vector<Point>& xy) const {
    ids.resize(e.count);
    xy.resize(e.count);
    curves_.read(e.offset, ids.data(), e.count * sizeof(PointId));
    curves_.read(e.offset + e.count * sizeof(PointId), xy.data(), e.count * sizeof(Point));
    if (e.closed != kNone && e.ccw != (depth(e.closed) % 2 == 0)) {
        std::reverse(ids.begin() + 1, ids.end());
        std::reverse(xy.begin() + 1, xy.end());
    }
}

std::vector<std::uint32_t> CurveStore::rank_of_closed() const {
    std::vector<std::uint32_t> rank(closed_count_);
    for (std::uint32_t k = 0; k < order_.size(); ++k)
        if (index_[order_[k]].closed != kNone) rank[index_[order_[k]].closed] = k;
    return rank;
}

StreamedCurves::Curve CurveStore::curve(const Entry& e, std::size_t k, const std::vector<std::uint32_t>& rank,
                                        std::span<const PointId> ids, std::span<const Point> xy) const {
    if (e.closed == kNone) return Curve{CurveKind::open, -1, ids, xy, k, -1};
    const std::uint32_t parent = parent_[e.closed];
    return Curve{CurveKind::closed, depth(e.closed), ids, xy, k, parent == kNone ? -1 : int(rank[parent])};
}

void CurveStore::for_each_curve(const std::function<void(std::size_t, const Curve&)>& visit) const {
    std::vector<PointId> ids;
    std::vector<Point> xy;
    const std::vector<std::uint32_t> rank = rank_of_closed();
    for (std::size_t k = 0; k < order_.size(); ++k) {
        visited(k);
        const Entry& e = index_[order_[k]];
        read(e, ids, xy);
        visit(k, curve(e, k, rank, ids, xy));
    }
}

void CurveStore::for_each_shape(const std::function<void(const Curve&, std::span<const Curve>)>& visit) const {
    // Holes by the curve-order rank of their outer boundary, then by their own.
    const std::vector<std::uint32_t> rank = rank_of_closed();
    std::vector<std::pair<std::uint32_t, std::uint32_t>> holes;
    for (std::uint32_t c = 0; c < closed_count_; ++c)
        if (depth_[c] % 2 != 0) holes.emplace_back(rank[parent_[c]], rank[c]);
    std::sort(holes.begin(), holes.end());
    std::size_t next_hole = 0;
    std::vector<PointId> ids;
    std::vector<Point> xy;
    std::vector<std::vector<PointId>> hole_ids;
    std::vector<std::vector<Point>> hole_xy;
    std::vector<Curve> hole_curves;
    for (std::uint32_t k = 0; k < order_.size(); ++k) {
        visited(k);
        const Entry& e = index_[order_[k]];
        if (e.closed != kNone && depth(e.closed) % 2 != 0) continue;  // a hole: written with its outer boundary
        read(e, ids, xy);
        if (e.closed == kNone) {
            visit(curve(e, k, rank, ids, xy), {});
            continue;
        }
        std::size_t count = 0;
        for (; next_hole < holes.size() && holes[next_hole].first == k; ++next_hole, ++count) {
            if (hole_ids.size() <= count) {
                hole_ids.emplace_back();
                hole_xy.emplace_back();
            }
            const Entry& h = index_[order_[holes[next_hole].second]];
            read(h, hole_ids[count], hole_xy[count]);
        }
        hole_curves.clear();
        for (std::size_t i = 0; i < count; ++i) {
            const std::uint32_t h = holes[next_hole - count + i].second;
            hole_curves.push_back(curve(index_[order_[h]], h, rank, hole_ids[i], hole_xy[i]));
        }
        visit(curve(e, k, rank, ids, xy), hole_curves);
    }
}

void CurveStore::for_each_isolated(
    const std::function<void(std::span<const PointId>, std::span<const Point>)>& visit) const {
    std::vector<PointId> ids;
    std::vector<Point> xy;
    for (std::size_t k = 0; k < isolated_lists_.lists(); ++k) {
        std::vector<SpilledPoint> points = isolated_lists_.read(k);
        if (points.empty()) continue;
        std::sort(points.begin(), points.end(), [](const SpilledPoint& l, const SpilledPoint& r) { return l.id < r.id; });
        ids.resize(points.size());
        xy.resize(points.size());
        for (std::size_t i = 0; i < points.size(); ++i) {
            ids[i] = points[i].id;
            xy[i] = points[i].xy;
        }
        visit(ids, xy);
    }
}

}  // namespace peel::detail::stream
