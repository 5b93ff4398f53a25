// A uniform grid of line segments: nearest-segment distance and candidate pairs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "peel/types.hpp"

namespace peel::evaluate::detail {

// A segment with the ids of its endpoints.
struct Segment {
    Point p, q;
    PointId a = 0, b = 0;
};

// Euclidean distance from point x to segment s.
double point_segment_distance(const Point& x, const Segment& s);

// True when s and t cross at one point interior to both (no shared end, not collinear).
bool properly_cross(const Segment& s, const Segment& t);

// Segments bucketed into square cells. Every cell a segment passes through
// lists it, so a ring search around a query is exact.
class SegmentGrid {
public:
    // cell_hint: the wanted cell size; it grows so that cells <= 4 x segments.
    SegmentGrid(std::vector<Segment> segments, double cell_hint);

    // Distance from x to the nearest segment (infinity when there are none).
    double nearest_distance(const Point& x) const;

    // Pairs (i < j) of segment indices that share at least one cell, each once.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> candidate_pairs() const;

    const std::vector<Segment>& segments() const { return segments_; }

private:
    std::size_t cell_of(double v, double origin, std::size_t count) const;
    void add_cells(std::uint32_t index, std::vector<std::pair<std::size_t, std::uint32_t>>& out) const;
    double ring_distance(const Point& x, std::size_t ci, std::size_t cj, std::size_t r, double best) const;
    double cell_distance(const Point& x, std::size_t cell, double best) const;

    std::vector<Segment> segments_;
    double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
    std::size_t nx_ = 1, ny_ = 1;
    std::vector<std::uint32_t> start_;  // CSR: cell c lists items_[start_[c] .. start_[c+1])
    std::vector<std::uint32_t> items_;
};

}  // namespace peel::evaluate::detail
