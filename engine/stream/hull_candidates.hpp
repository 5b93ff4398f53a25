// Hull candidates of the streaming path's second pass: the points that may be
// on the global hull, with their ids.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/stream/window.hpp"
#include "engine/tile/grid.hpp"
#include "engine/triangulate/hull.hpp"
#include "peel/types.hpp"

namespace peel::detail::stream {

// Hull candidates: the points not strictly inside the filter polygon (the
// octagon of extremes, then the hull of the candidates kept so far), with
// their ids; reduced to the points on their own hull when they grow large.
class HullCandidates {
public:
    explicit HullCandidates(std::vector<Point> octagon);

    // False when p is surely not a hull point (strictly inside the filter polygon).
    bool may_be_on_hull(const Point& p) const {
        return filter_.empty() || (!box_.contains(p) && !strictly_inside_fan(filter_, p));
    }

    // Keeps a point that may be on the hull.
    void add(const Point& p, PointId id) {
        xy_.push_back(p);
        id_.push_back(id);
    }

    // Reduces the candidates when they have grown large; call between chunks
    // (the filter polygon changes).
    void reduce_when_large() {
        if (xy_.size() >= cap_) reduce();
    }

    // Keeps only the candidates on their own hull now (before they are sent elsewhere).
    void reduce();

    // The candidates kept, and their ids.
    std::span<const Point> points() const { return xy_; }
    std::span<const PointId> ids() const { return id_; }

    // The global hull. Throws NotTileable (collinear input).
    GlobalHull hull();

private:
    // Drops repeated coordinates, keeping the smallest id of each.
    void distinct();

    std::vector<Point> filter_;
    InnerBox box_;  // inside filter_: most points need no fan test
    std::vector<Point> xy_;
    std::vector<PointId> id_;
    std::size_t cap_;
};

// Where each point of a chunk of the input falls (its occupancy cell's column
// and row) and whether it may be a hull point: the per-point work of the
// passes that spill or route the input, done in parallel before their serial loop.
struct ChunkCells {
    std::vector<std::uint32_t> column, row;
    std::vector<char> candidate;

    // Fills the three for chunk, cells of grid g.
    void locate(const Grid& g, const HullCandidates& candidates, std::span<const Point> chunk);
};

}  // namespace peel::detail::stream
