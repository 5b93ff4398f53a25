// Two-shortest choices across blocks: a choice towards a vertex of another
// block is a final edge once that block made the same choice back.
#pragma once

#include <cstddef>
#include <vector>

#include "engine/stream/blocks.hpp"
#include "engine/stream/curve_feed.hpp"
#include "engine/stream/window.hpp"
#include "peel/types.hpp"

namespace peel::detail::stream {

// Two-shortest choices across blocks, waiting for the other block.
class CrossChoices {
public:
    explicit CrossChoices(std::size_t blocks) : toward_(blocks), done_(blocks, 0) {}

    // Matches block b's choices towards other blocks with those made before
    // (call once per block, in block order): a choice that a processed block
    // returned is a final edge (appended to edges); the others wait for their
    // block. With curves, also the final edges' coordinates and the waiting choices.
    void match_block(std::size_t b, const std::vector<CrossChoice>& choices, const Blocks& blocks,
                     std::vector<Edge>& edges, BlockCurveInput* curves);

private:
    std::vector<std::vector<Edge>> toward_;  // per block: choices made towards its vertices
    std::vector<char> done_;
};

}  // namespace peel::detail::stream
