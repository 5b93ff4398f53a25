// Greedy flower-centre selection and the simplified point set.
#include "engine/noise/centres.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "engine/noise/point_index.hpp"
#include "engine/peel/degree_constraint.hpp"
#include "peel/edge_order.hpp"

namespace peel {
namespace {

// splitmix64's finaliser: a fixed, well-mixed 64-bit permutation.
std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// The bits of a coordinate, with -0.0 read as 0.0 (they are the same coordinate).
std::uint64_t coordinate_bits(double v) { return std::bit_cast<std::uint64_t>(v == 0.0 ? 0.0 : v); }

// Candidate coordinates in greedy order.
std::vector<Point> in_priority_order(std::span<const Point> points, std::span<const PointId> candidates,
                                     std::vector<PointId>& order) {
    order.assign(candidates.begin(), candidates.end());
    tbb::parallel_sort(order.begin(), order.end(),
                       [&](PointId a, PointId b) { return higher_priority(points[a], points[b]); });
    std::vector<Point> ordered(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) ordered[i] = points[order[i]];
    return ordered;
}

}  // namespace

std::uint64_t priority_hash(const Point& p) {
    return mix(coordinate_bits(p.x) ^ mix(coordinate_bits(p.y) + 0x9e3779b97f4a7c15ull));
}

bool higher_priority(const Point& p, const Point& q) {
    const std::uint64_t hp = priority_hash(p), hq = priority_hash(q);
    return hp != hq ? hp < hq : lex_less(p, q);
}

std::vector<PointId> select_centres(std::span<const Point> points, std::span<const PointId> candidates, double mu) {
    std::vector<PointId> order;
    const std::vector<Point> ordered = in_priority_order(points, candidates, order);
    const PointIndex index(ordered);
    const double mu2 = mu * mu;
    // In priority order every earlier candidate is decided: a selected one
    // suppresses the candidates in its disc, and only later ones read the mark.
    std::vector<std::uint8_t> suppressed(ordered.size(), 0);
    std::vector<std::uint32_t> disc;
    std::vector<PointId> centres;
    for (std::uint32_t i = 0; i < ordered.size(); ++i) {
        if (suppressed[i]) continue;
        centres.push_back(order[i]);
        disc.clear();
        index.within(ordered[i], mu2, disc);
        for (std::uint32_t j : disc) suppressed[j] = 1;
    }
    std::sort(centres.begin(), centres.end());
    return centres;
}

std::vector<std::uint8_t> covered_by_centres(std::span<const Point> points, std::span<const PointId> vertices,
                                             std::span<const PointId> centres, double mu) {
    std::vector<Point> centre_points(centres.size());
    for (std::size_t i = 0; i < centres.size(); ++i) centre_points[i] = points[centres[i]];
    const PointIndex index(std::move(centre_points));
    std::vector<std::uint8_t> covered(points.size(), 0);
    const double mu2 = mu * mu;
    tbb::parallel_for(std::size_t{0}, vertices.size(), [&](std::size_t i) {
        const PointId p = vertices[i];
        covered[p] = index.any_within(points[p], mu2);
    });
    for (PointId c : centres) covered[c] = 0;
    return covered;
}

double median_spacing(std::span<const Point> points, std::span<const PointId> vertices,
                      std::span<const PointId> nearest) {
    std::vector<double> lengths2;
    lengths2.reserve(vertices.size());
    for (PointId p : vertices)
        if (nearest[p] != ShortestTwo::kNone) lengths2.push_back(squared_length(points[p], points[nearest[p]]));
    if (lengths2.empty()) return 0.0;
    const auto middle = lengths2.begin() + static_cast<std::ptrdiff_t>(lengths2.size() / 2);
    std::nth_element(lengths2.begin(), middle, lengths2.end());
    return std::sqrt(*middle);
}

}  // namespace peel
