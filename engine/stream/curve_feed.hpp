// Feeds each peeled block's final edges into the curve pieces and tells them
// when a vertex has all its edges: once its block is done and every block
// its choices point into is done too.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "engine/stream/curve_pieces.hpp"
#include "engine/stream/curve_store.hpp"
#include "engine/stream/spill.hpp"

namespace peel::detail::stream {

// What a block adds to the curves once its edges are final.
struct BlockCurveInput {
    std::size_t block = 0;
    std::vector<SpilledPoint> owned;      // the block's points, ascending id
    std::vector<PointId> duplicates;      // the block's duplicate ids, ascending
    std::vector<Edge> edges;              // the final edges found at this block
    std::vector<Point> edge_xy;           // two a edge: the coordinates of a, b
    std::vector<std::pair<PointId, std::uint32_t>> waiting;  // own vertices' choices into blocks not done yet
};

// The vertex bookkeeping between the blocks and the curve pieces.
class CurveFeed {
public:
    CurveFeed(std::size_t points, std::size_t blocks, CurveStore& store);

    // Adds block input.block: its edges, then the vertices final now.
    void add(const BlockCurveInput& input);
    // Checks, after the last block, that every curve was handed on.
    void finish() const;
    // Vertices held in unfinished pieces.
    std::size_t held() const { return pieces_.open_vertices(); }

private:
    struct Pending {
        Point xy;
        std::uint32_t choices = 0;  // into blocks not done yet
    };

    // Degree of v in the final edges added so far (2 bits a vertex).
    unsigned degree(PointId v) const { return (degree_[v >> 2] >> ((v & 3) * 2)) & 3u; }
    void count_edge_end(PointId v) { degree_[v >> 2] = std::uint8_t(degree_[v >> 2] + (1u << ((v & 3) * 2))); }
    // Vertex v has all its edges.
    void finalize(PointId v, const Point& xy);

    CurveStore& store_;
    CurvePieces pieces_;
    std::vector<std::uint8_t> degree_;
    std::unordered_map<PointId, Pending> pending_;
    std::vector<std::vector<PointId>> waiting_on_;  // per block: vertices with a choice into it
};

}  // namespace peel::detail::stream
