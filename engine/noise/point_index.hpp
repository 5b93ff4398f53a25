// Disc queries over a fixed point set (a FLANN single kd-tree behind a small
// interface, so FLANN stays in one translation unit).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "peel/types.hpp"

namespace peel {

// An exact closed-disc index: "within r2" means squared_length(q, p) <= r2,
// the one double formula of the edge order; FLANN only narrows the search.
class PointIndex {
public:
    // Indexes the points (kept inside the index; move them in to avoid a copy).
    explicit PointIndex(std::vector<Point> points);
    ~PointIndex();
    PointIndex(const PointIndex&) = delete;
    PointIndex& operator=(const PointIndex&) = delete;

    // Appends to out the indices of the points within squared distance r2 of q. Thread-safe.
    void within(const Point& q, double r2, std::vector<std::uint32_t>& out) const;

    // True when some point lies within squared distance r2 of q. Thread-safe.
    bool any_within(const Point& q, double r2) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace peel
