// What the stages after Step 2 need from each vertex's Delaunay star: the
// flower test of the noise stage (docs/design.md §7) and the two shortest Delaunay
// edges that the self-intersection stage proposes from (docs/design.md §6).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/prune/degree_constraint.hpp"
#include "engine/geometry/edge_order.hpp"
#include "peel/types.hpp"

namespace peel::detail {

// Which per-vertex facts a run collects (the flower count is always collected).
struct StarNeeds {
    bool flowers = false;  // the flower flag of every vertex
    bool nearest = false;  // the two shortest Delaunay neighbours of every vertex
};

// Per-vertex facts from the Delaunay stars, indexed like the run's vertices.
struct StarSummary {
    std::vector<std::uint8_t> flower;  // 1: longest / shortest incident edge < 2 (when requested)
    std::vector<PointId> nearest;      // shortest Delaunay neighbour, ShortestTwo::kNone if none
    std::vector<PointId> second;       // second shortest, ShortestTwo::kNone if none

    // Sizes the requested arrays for point_count vertices.
    void prepare(const StarNeeds& needs, std::size_t point_count) {
        if (needs.flowers) flower.assign(point_count, 0);
        if (needs.nearest) {
            nearest.assign(point_count, ShortestTwo::kNone);
            second.assign(point_count, ShortestTwo::kNone);
        }
    }
};

// Shortest-edge lengths of all vertices, of the flower vertices and of the
// same-side vertices (their two nearest neighbours less than 90 degrees apart),
// counted in bins of 1/16 octave of the squared length (the sign-free top 15
// bits of the double). Bins are exact counts, so every path gets the same histogram.
struct SpacingHistogram {
    static constexpr std::size_t kBins = std::size_t{1} << 15;
    std::vector<std::uint32_t> all, flowers, same_side;

    // The bin of a squared length.
    static std::size_t bin(double length2) { return std::size_t(std::bit_cast<std::uint64_t>(length2) >> 48) & (kBins - 1); }
    // The smallest squared length in bin b.
    static double lower_edge(std::size_t b) { return std::bit_cast<double>(std::uint64_t(b) << 48); }

    // Counts one vertex by its shortest squared edge length.
    void add(double shortest2, bool flower, bool same) {
        if (all.empty()) {
            all.assign(kBins, 0);
            flowers.assign(kBins, 0);
            same_side.assign(kBins, 0);
        }
        const std::size_t b = bin(shortest2);
        ++all[b];
        flowers[b] += flower;
        same_side[b] += same;
    }
    // Adds another histogram's counts.
    void merge(const SpacingHistogram& other) {
        if (other.all.empty()) return;
        if (all.empty()) {
            all.assign(kBins, 0);
            flowers.assign(kBins, 0);
            same_side.assign(kBins, 0);
        }
        for (std::size_t b = 0; b < kBins; ++b) {
            all[b] += other.all[b];
            flowers[b] += other.flowers[b];
            same_side[b] += other.same_side[b];
        }
    }
};

// What the noise verdict reads from a histogram: vertices whose shortest edge is
// at most 1.5 times the (binned) median spacing are "dense", and among them the
// flowers and the same-side vertices.
struct FlowerCensus {
    std::size_t dense = 0;
    std::size_t dense_flowers = 0;
    std::size_t dense_same_side = 0;
};

// Counts the dense vertices and dense flowers of a histogram.
inline FlowerCensus census(const SpacingHistogram& h) {
    FlowerCensus c;
    if (h.all.empty()) return c;
    std::size_t total = 0;
    for (std::uint32_t n : h.all) total += n;
    std::size_t median = 0;
    for (std::size_t seen = 0; median < SpacingHistogram::kBins; ++median)
        if ((seen += h.all[median]) * 2 >= total) break;
    const std::size_t last = SpacingHistogram::bin(2.25 * SpacingHistogram::lower_edge(median));
    for (std::size_t b = 0; b <= last && b < SpacingHistogram::kBins; ++b) {
        c.dense += h.all[b];
        c.dense_flowers += h.flowers[b];
        c.dense_same_side += h.same_side[b];
    }
    return c;
}

// True when edge pq, of squared length pq2, is shorter than edge rs, of squared
// length rs2 (both from squared_length): the same answer as shorter() on their
// edge keys, which compares squared lengths first; the keys are built only on a tie.
inline bool shorter_by_length(const Point& p, const Point& q, double pq2, const Point& r, const Point& s, double rs2) {
    if (pq2 != rs2) return pq2 < rs2;
    return shorter(edge_key(p, q), edge_key(r, s));
}

// The two shortest edges from a fixed vertex v among those offered, by the edge order.
class NearestTwo {
public:
    NearestTwo(std::span<const Point> points, PointId v) : points_(points), v_(v) {}

    // Offers neighbour q, length2 being squared_length(v, q).
    void offer(PointId q, double length2) {
        if (first_ == ShortestTwo::kNone || closer(q, length2, first_, first2_)) {
            second_ = first_;
            second2_ = first2_;
            first_ = q;
            first2_ = length2;
        } else if (second_ == ShortestTwo::kNone || closer(q, length2, second_, second2_)) {
            second_ = q;
            second2_ = length2;
        }
    }

    // The shortest neighbour offered, ShortestTwo::kNone if none.
    PointId first() const { return first_; }
    // The second shortest, ShortestTwo::kNone if fewer than two.
    PointId second() const { return second_; }

private:
    // True when edge vq (squared length q2) is shorter than edge vr (squared length r2).
    bool closer(PointId q, double q2, PointId r, double r2) const {
        const Point& v = points_[v_];
        return shorter_by_length(v, points_[q], q2, v, points_[r], r2);
    }

    std::span<const Point> points_;
    PointId v_;
    PointId first_ = ShortestTwo::kNone, second_ = ShortestTwo::kNone;
    double first2_ = 0.0, second2_ = 0.0;
};

// Accumulates one vertex's star, one finite neighbour at a time.
class StarScan {
public:
    StarScan(std::span<const Point> points, PointId v) : points_(points), v_(v), nearest_(points, v) {}

    // Notes that the star is open: v is on the convex hull.
    void add_infinite() { on_hull_ = true; }

    // Takes finite Delaunay neighbour q into account.
    void add(PointId q) { add(q, squared_length(points_[v_], points_[q])); }

    // Takes finite Delaunay neighbour q into account, length2 being squared_length(v, q).
    void add(PointId q, double length2) {
        min2_ = std::min(min2_, length2);
        max2_ = std::max(max2_, length2);  // no branches on random lengths
        ++count_;
        nearest_.offer(q, length2);
    }

    // The flower test: longest / shortest incident edge < 2, in squared lengths.
    bool flower() const { return count_ > 0 && max2_ < 4.0 * min2_; }

    // True when the two nearest neighbours lie less than 90 degrees apart, seen
    // from v: on a clean curve they lie on either side of v (but at an end, a
    // sharp corner or a near contact); in a noisy band, often on one side.
    bool same_side() const {
        if (nearest_.second() == ShortestTwo::kNone) return false;
        const Point& v = points_[v_];
        const Point& a = points_[nearest_.first()];
        const Point& b = points_[nearest_.second()];
        return (a.x - v.x) * (b.x - v.x) + (a.y - v.y) * (b.y - v.y) > 0.0;
    }

    // Stores the facts the summary asks for under index `at` and counts the
    // vertex in the histogram; returns the flower flag.
    bool store(StarSummary& summary, PointId at, SpacingHistogram& histogram) const {
        const bool is_flower = flower();
        // Hull vertices have an open fan of triangles: their flowers say nothing
        // about noise, so the verdict's histogram leaves them out.
        if (count_ > 0 && !on_hull_) histogram.add(min2_, is_flower, same_side());
        if (!summary.flower.empty()) summary.flower[at] = is_flower;
        if (!summary.nearest.empty()) {
            summary.nearest[at] = nearest_.first();
            summary.second[at] = nearest_.second();
        }
        return is_flower;
    }

private:
    std::span<const Point> points_;
    PointId v_;
    std::size_t count_ = 0;
    bool on_hull_ = false;
    double min2_ = INFINITY, max2_ = -INFINITY;  // over the finite neighbours so far
    NearestTwo nearest_;
};

}  // namespace peel::detail
