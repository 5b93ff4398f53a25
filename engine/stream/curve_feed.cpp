// A vertex's final edges come from its own block and from the blocks its
// cross-block choices point into (an edge is final when the later of its two
// blocks is peeled); the vertex is final once all of those are done.
#include "engine/stream/curve_feed.hpp"

#include <algorithm>
#include <stdexcept>

namespace peel::detail::stream {

CurveFeed::CurveFeed(std::size_t points, std::size_t blocks, CurveStore& store)
    : store_(store),
      pieces_([&store](CurveKind kind, std::span<PointId> ids, std::span<Point> xy) {
          store.add_curve(kind, ids, xy);
      }),
      degree_(points / 4 + 1, 0),
      waiting_on_(blocks) {}

void CurveFeed::finalize(PointId v, const Point& xy) {
    const unsigned d = degree(v);
    if (d == 0) store_.add_isolated(v, xy);
    else if (d == 1) pieces_.end_final(v);
}

void CurveFeed::add(const BlockCurveInput& in) {
    for (std::size_t i = 0; i < in.edges.size(); ++i) {
        const Edge& e = in.edges[i];
        pieces_.add_edge(e.a, in.edge_xy[2 * i], e.b, in.edge_xy[2 * i + 1]);
        count_edge_end(e.a);
        count_edge_end(e.b);
    }
    std::vector<PointId> waiting;
    for (const auto& [v, block] : in.waiting) {
        waiting_on_[block].push_back(v);
        waiting.push_back(v);
    }
    std::sort(waiting.begin(), waiting.end());
    auto next_waiting = waiting.begin();
    auto next_duplicate = in.duplicates.begin();
    for (const SpilledPoint& p : in.owned) {
        while (next_duplicate != in.duplicates.end() && *next_duplicate < p.id) ++next_duplicate;
        if (next_duplicate != in.duplicates.end() && *next_duplicate == p.id) continue;
        const auto first = next_waiting;
        while (next_waiting != waiting.end() && *next_waiting == p.id) ++next_waiting;
        if (first == next_waiting) finalize(p.id, p.xy);
        else pending_[p.id] = Pending{p.xy, static_cast<std::uint32_t>(next_waiting - first)};
    }
    for (PointId v : waiting_on_[in.block]) {
        const auto it = pending_.find(v);
        if (it == pending_.end()) throw std::logic_error("curve feed: a choice into a block from no pending vertex");
        if (--it->second.choices > 0) continue;
        finalize(v, it->second.xy);
        pending_.erase(it);
    }
    std::vector<PointId>().swap(waiting_on_[in.block]);
}

void CurveFeed::finish() const {
    if (!pending_.empty() || pieces_.open_pieces() != 0)
        throw std::logic_error("curve feed: curves left unfinished after the last block");
}

}  // namespace peel::detail::stream
