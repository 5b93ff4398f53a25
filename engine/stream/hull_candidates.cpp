// Hull candidates of the streaming path.
#include "engine/stream/hull_candidates.hpp"

#include <algorithm>
#include <cstdint>

#include <tbb/parallel_for.h>

#include "engine/tile/grid.hpp"

namespace peel::detail::stream {
namespace {

constexpr std::size_t kCandidatesFirstCap = std::size_t{1} << 20;  // hull candidates kept before reducing

}  // namespace

HullCandidates::HullCandidates(std::vector<Point> octagon)
    : filter_(std::move(octagon)), box_(inner_box(filter_)), cap_(kCandidatesFirstCap) {}

// The global hull. Throws NotTileable (collinear input).
GlobalHull HullCandidates::hull() {
    distinct();
    GlobalHull hull;
    hull.edges = hull_edges_of(xy_);
    std::vector<char> on_hull(xy_.size(), 0);
    for (Edge& e : hull.edges) {
        on_hull[e.a] = 1;
        on_hull[e.b] = 1;
        e = make_edge(id_[e.a], id_[e.b]);
    }
    std::sort(hull.edges.begin(), hull.edges.end());
    for (std::size_t k = 0; k < xy_.size(); ++k)
        if (on_hull[k]) hull.vertices.push_back(xy_[k]);
    return hull;
}

// Drops repeated coordinates, keeping the smallest id of each.
void HullCandidates::distinct() {
    std::vector<std::uint32_t> order(xy_.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) {
        if (xy_[l].x != xy_[r].x) return xy_[l].x < xy_[r].x;
        if (xy_[l].y != xy_[r].y) return xy_[l].y < xy_[r].y;
        return id_[l] < id_[r];
    });
    std::vector<Point> xy;
    std::vector<PointId> id;
    for (std::uint32_t k : order) {
        if (!xy.empty() && xy.back() == xy_[k]) continue;
        xy.push_back(xy_[k]);
        id.push_back(id_[k]);
    }
    xy_.swap(xy);
    id_.swap(id);
}

// Keeps only the candidates on their own hull (the others are inside the global hull).
void HullCandidates::reduce() {
    distinct();
    try {
        std::vector<char> on_hull(xy_.size(), 0);
        for (const Edge& e : hull_edges_of(xy_)) {
            on_hull[e.a] = 1;
            on_hull[e.b] = 1;
        }
        std::size_t out = 0;
        for (std::size_t k = 0; k < xy_.size(); ++k) {
            if (!on_hull[k]) continue;
            xy_[out] = xy_[k];
            id_[out] = id_[k];
            ++out;
        }
        xy_.resize(out);
        id_.resize(out);
        if (std::vector<Point> ring = convex_ring(xy_); !ring.empty()) {
            filter_ = std::move(ring);
            box_ = inner_box(filter_);
        }
    } catch (const NotTileable&) {
        // collinear so far: nothing to drop yet
    }
    cap_ = std::max(cap_, 2 * xy_.size());
}

void ChunkCells::locate(const Grid& g, const HullCandidates& candidates, std::span<const Point> chunk) {
    column.resize(chunk.size());
    row.resize(chunk.size());
    candidate.resize(chunk.size());
    tbb::parallel_for(std::size_t{0}, chunk.size(), [&](std::size_t i) {
        column[i] = g.column(chunk[i].x);
        row[i] = g.row(chunk[i].y);
        candidate[i] = candidates.may_be_on_hull(chunk[i]);
    });
}

}  // namespace peel::detail::stream
