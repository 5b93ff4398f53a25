// Disc queries over a fixed point set: a hashed grid of cells when the caller
// knows the query scale, else a FLANN single kd-tree (FLANN stays in one
// translation unit behind this small interface).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "peel/types.hpp"

namespace peel::detail {

// An exact closed-disc index: "within r2" means squared_length(q, p) <= r2,
// the one double formula of the edge order; the grid or the tree only narrows the search.
class PointIndex {
public:
    // Indexes the points (kept inside the index; move them in to avoid a copy).
    // cell_side > 0: a grid of that side, for queries of about that radius
    // (falls back to the tree where the cells would not fit 32-bit indices).
    explicit PointIndex(std::vector<Point> points, double cell_side = 0.0);
    ~PointIndex();
    PointIndex(const PointIndex&) = delete;
    PointIndex& operator=(const PointIndex&) = delete;

    // Appends to out the indices of the points within squared distance r2 of q,
    // in no particular order. Thread-safe.
    void within(const Point& q, double r2, std::vector<std::uint32_t>& out) const;

    // True when some point lies within squared distance r2 of q. Thread-safe.
    bool any_within(const Point& q, double r2) const;

private:
    struct Impl;
    struct Grid;
    std::unique_ptr<Impl> impl_;
};

}  // namespace peel::detail
