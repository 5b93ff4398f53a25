// Greedy flower-centre selection and the simplified point set.
#include "engine/noise/centres.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_set>
#include <utility>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "engine/noise/hash_mix.hpp"
#include "engine/noise/point_index.hpp"
#include "engine/prune/degree_constraint.hpp"
#include "engine/geometry/edge_order.hpp"

namespace peel::detail {
namespace {

// The bits of a coordinate, with -0.0 read as 0.0 (they are the same coordinate).
std::uint64_t coordinate_bits(double v) { return std::bit_cast<std::uint64_t>(v == 0.0 ? 0.0 : v); }

// The cells of a grid of side just under r / sqrt(2) that hold a centre: two
// points in one cell are closer than r (the 0.1 % margin keeps that true through
// the rounding of the cell arithmetic), so a vertex in such a cell is covered
// without a tree query. Vertices elsewhere still get the exact query.
class CentreCells {
public:
    CentreCells(std::span<const Point> centres, double r) : side_(0.999 * r / std::sqrt(2.0)) {
        if (!(side_ > 0.0) || !std::isfinite(side_)) return;
        cells_.reserve(centres.size());
        for (const Point& c : centres)
            if (const auto key = cell_of(c)) cells_.insert(*key);
    }

    // True when p's cell holds a centre (so one lies within r of p).
    bool shares_cell(const Point& p) const {
        if (cells_.empty()) return false;
        const auto key = cell_of(p);
        return key && cells_.count(*key) > 0;
    }

private:
    // The cell of p as one 64-bit key; none where the cell index leaves 32 bits.
    std::optional<std::uint64_t> cell_of(const Point& p) const {
        const double cx = std::floor(p.x / side_), cy = std::floor(p.y / side_);
        constexpr double kLimit = 2147483647.0;
        if (!(std::abs(cx) < kLimit && std::abs(cy) < kLimit)) return std::nullopt;
        const auto half = [](double c) { return std::uint64_t(std::uint32_t(std::int32_t(c))); };
        return (half(cx) << 32) | half(cy);
    }

    // Cell keys are two packed indices: mixed, or nearby cells crowd few buckets.
    struct MixedKey {
        std::size_t operator()(std::uint64_t key) const { return std::size_t(mix(key)); }
    };

    double side_;
    std::unordered_set<std::uint64_t, MixedKey> cells_;
};

}  // namespace

std::uint64_t priority_hash(const Point& p) {
    return mix(coordinate_bits(p.x) ^ mix(coordinate_bits(p.y) + 0x9e3779b97f4a7c15ull));
}

bool higher_priority(const Point& p, const Point& q) {
    const std::uint64_t hp = priority_hash(p), hq = priority_hash(q);
    return hp != hq ? hp < hq : lex_less(p, q);
}

std::vector<PointId> in_priority_order(std::span<const Point> points, std::span<const PointId> candidates) {
    struct Keyed {
        std::uint64_t hash;
        PointId id;
    };
    std::vector<Keyed> keyed(candidates.size());
    tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t i) {
        keyed[i] = {priority_hash(points[candidates[i]]), candidates[i]};
    });
    tbb::parallel_sort(keyed.begin(), keyed.end(), [&](const Keyed& a, const Keyed& b) {
        return a.hash != b.hash ? a.hash < b.hash : lex_less(points[a.id], points[b.id]);
    });
    std::vector<PointId> order(keyed.size());
    for (std::size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].id;
    return order;
}

std::vector<PointId> select_centres(std::span<const Point> points, std::span<const PointId> by_priority, double mu) {
    std::vector<Point> ordered(by_priority.size());
    for (std::size_t i = 0; i < by_priority.size(); ++i) ordered[i] = points[by_priority[i]];
    const PointIndex index(std::move(ordered), mu);  // every query is a disc of radius μ
    const double mu2 = mu * mu;
    // In priority order every earlier candidate is decided: a selected one
    // suppresses the candidates in its disc, and only later ones read the mark.
    std::vector<std::uint8_t> suppressed(by_priority.size(), 0);
    std::vector<std::uint32_t> disc;
    std::vector<PointId> centres;
    for (std::uint32_t i = 0; i < by_priority.size(); ++i) {
        if (suppressed[i]) continue;
        centres.push_back(by_priority[i]);
        disc.clear();
        index.within(points[by_priority[i]], mu2, disc);
        for (std::uint32_t j : disc) suppressed[j] = 1;
    }
    std::sort(centres.begin(), centres.end());
    return centres;
}

std::vector<std::uint8_t> covered_by_centres(std::span<const Point> points, std::span<const PointId> vertices,
                                             std::span<const PointId> centres, double mu) {
    std::vector<Point> centre_points(centres.size());
    for (std::size_t i = 0; i < centres.size(); ++i) centre_points[i] = points[centres[i]];
    const CentreCells cells(centre_points, mu);
    const PointIndex index(std::move(centre_points), mu);  // every query is a disc of radius mu
    std::vector<std::uint8_t> covered(points.size(), 0);
    const double mu2 = mu * mu;
    tbb::parallel_for(std::size_t{0}, vertices.size(), [&](std::size_t i) {
        const PointId p = vertices[i];
        covered[p] = cells.shares_cell(points[p]) || index.any_within(points[p], mu2);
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

}  // namespace peel::detail
