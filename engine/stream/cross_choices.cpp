// Two-shortest choices across blocks.
#include "engine/stream/cross_choices.hpp"

#include <algorithm>

namespace peel::detail::stream {

// Matches block b's choices towards other blocks with those made before.
void CrossChoices::match_block(std::size_t b, const std::vector<CrossChoice>& choices, const Blocks& blocks,
                               std::vector<Edge>& edges, BlockCurveInput* curves) {
    std::vector<Edge>& waiting = toward_[b];
    std::sort(waiting.begin(), waiting.end());
    for (const CrossChoice& c : choices) {
        const std::size_t other = blocks.block_of(c.to_xy);
        const Edge e = make_edge(c.from, c.to);
        if (!done_[other]) {
            toward_[other].push_back(e);
            if (curves) curves->waiting.emplace_back(c.from, static_cast<std::uint32_t>(other));
        } else if (std::binary_search(waiting.begin(), waiting.end(), e)) {
            edges.push_back(e);
            if (curves) {
                curves->edge_xy.push_back(e.a == c.from ? c.from_xy : c.to_xy);
                curves->edge_xy.push_back(e.a == c.from ? c.to_xy : c.from_xy);
            }
        }
    }
    std::vector<Edge>().swap(waiting);
    done_[b] = 1;
}

}  // namespace peel::detail::stream
