// Spatial indexes of line segments: a bounding-box tree for nearest-segment
// distances and a uniform grid for candidate crossing pairs.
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

// Squared Euclidean distance from point x to segment s.
double point_segment_distance2(const Point& x, const Segment& s);

// Euclidean distance from point x to segment s (the square root of the above).
double point_segment_distance(const Point& x, const Segment& s);

// True when s and t cross at one point interior to both (no shared end, not collinear).
bool properly_cross(const Segment& s, const Segment& t);

// A bounding-box tree over segments (median splits): exact nearest-segment
// distance in about logarithmic time, however far the query is.
class SegmentTree {
public:
    explicit SegmentTree(std::vector<Segment> segments);

    // Distance from x to the nearest segment (infinity when there are none).
    double nearest_distance(const Point& x) const { return nearest(x, kNoHint).first; }

    // The distance and index of the nearest segment; a hint (a segment that is
    // probably near, e.g. the answer for the previous sample) only speeds it up.
    static constexpr std::uint32_t kNoHint = 0xffffffffu;
    std::pair<double, std::uint32_t> nearest(const Point& x, std::uint32_t hint) const;

    const std::vector<Segment>& segments() const { return segments_; }

private:
    struct Node {
        double x0, y0, x1, y1;         // bounding box of the node's segments
        std::uint32_t begin, end;      // the node's range of order_
        std::uint32_t left = 0, right = 0;  // children; 0 for a leaf
    };
    std::uint32_t build(std::uint32_t begin, std::uint32_t end);
    static double box_distance2(const Node& n, const Point& x);

    std::vector<Segment> segments_;
    std::vector<std::uint32_t> order_;
    std::vector<Node> nodes_;
};

// Segments bucketed into square cells; every cell a segment passes through lists it.
class SegmentGrid {
public:
    // cell_hint: the wanted cell size; it grows so that cells <= 4 x segments.
    SegmentGrid(std::vector<Segment> segments, double cell_hint);

    // Pairs (i < j) of segment indices that share at least one cell, each once.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> candidate_pairs() const;

    const std::vector<Segment>& segments() const { return segments_; }

private:
    std::size_t cell_of(double v, double origin, std::size_t count) const;
    void add_cells(std::uint32_t index, std::vector<std::pair<std::size_t, std::uint32_t>>& out) const;

    std::vector<Segment> segments_;
    double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
    std::size_t nx_ = 1, ny_ = 1;
    std::vector<std::uint32_t> start_;  // CSR: cell c lists items_[start_[c] .. start_[c+1])
    std::vector<std::uint32_t> items_;
};

}  // namespace peel::evaluate::detail
