// Which closed truth curves the result follows, as one closed curve each.
#include <cmath>
#include <set>

#include "peel/evaluate/metrics.hpp"
#include "segment_grid.hpp"

namespace peel::evaluate {
namespace {

constexpr std::size_t kProbes = 8;

// Length of a closed vertex cycle.
double ring_length(std::span<const Point> points, const std::vector<PointId>& ring) {
    double length = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const Point& p = points[ring[i]];
        const Point& q = points[ring[(i + 1) % ring.size()]];
        length += std::hypot(q.x - p.x, q.y - p.y);
    }
    return length;
}

}  // namespace

RingScore score_rings(std::span<const Point> points, std::span<const Edge> truth, std::span<const Edge> result,
                      double reach) {
    RingScore score;
    std::vector<std::vector<PointId>> rings;
    for (Chain& chain : chains(points.size(), truth))
        if (chain.closed) rings.push_back(std::move(chain.ids));
    score.rings = rings.size();
    std::vector<detail::Segment> segments;
    std::vector<std::size_t> ring_of_segment;
    for (std::size_t k = 0; k < rings.size(); ++k)
        for (std::size_t i = 0; i < rings[k].size(); ++i) {
            const PointId a = rings[k][i], b = rings[k][(i + 1) % rings[k].size()];
            segments.push_back({points[a], points[b], a, b});
            ring_of_segment.push_back(k);
        }
    std::vector<std::size_t> followers(rings.size(), 0);
    const detail::SegmentTree tree(std::move(segments));
    for (const Chain& chain : chains(points.size(), result)) {
        if (!chain.closed) {
            ++score.fragments;
            continue;
        }
        if (rings.empty()) continue;
        std::set<std::size_t> owners;
        bool near = true;
        for (std::size_t k = 0; k < kProbes && near; ++k) {
            const auto [distance, segment] = tree.nearest(points[chain.ids[k * chain.ids.size() / kProbes]],
                                                          detail::SegmentTree::kNoHint);
            near = distance <= reach;
            if (near) owners.insert(ring_of_segment[segment]);
        }
        if (!near || owners.size() != 1) continue;
        const std::size_t ring = *owners.begin();
        const double ratio = ring_length(points, chain.ids) / ring_length(points, rings[ring]);
        if (ratio >= 0.5 && ratio <= 2.0) ++followers[ring];
    }
    for (std::size_t f : followers) score.recovered += f == 1;
    return score;
}

}  // namespace peel::evaluate
