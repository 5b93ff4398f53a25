// The hashed grid and the FLANN kd-tree behind PointIndex.
#include "engine/noise/point_index.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>

#include "engine/geometry/edge_order.hpp"
#include "engine/noise/hash_mix.hpp"

namespace peel::detail {
namespace {

using Tree = flann::KDTreeSingleIndex<flann::L2_Simple<double>>;

// FLANN's own squared distances may round differently and it keeps only
// distances strictly below its radius: search a slightly larger disc and let
// squared_length decide.
double search_radius(double r2) {
    return std::nextafter(r2 * (1.0 + 1e-9), std::numeric_limits<double>::infinity());
}

// Collects the candidates FLANN visits that pass the exact test.
class WithinSet : public flann::ResultSet<double> {
public:
    WithinSet(const Point& q, double r2, std::span<const Point> points, std::vector<std::uint32_t>* out, bool first_only)
        : q_(q), r2_(r2), radius_(search_radius(r2)), points_(points), out_(out), first_only_(first_only) {}
    bool full() const override { return true; }
    void addPoint(double, size_t index) override {
        if (found_ && first_only_) return;
        if (squared_length(q_, points_[index]) > r2_) return;
        found_ = true;
        if (out_) out_->push_back(static_cast<std::uint32_t>(index));
    }
    // After a first hit an existence query prunes every remaining branch.
    double worstDist() const override { return found_ && first_only_ ? -1.0 : radius_; }
    bool found() const { return found_; }

private:
    Point q_;
    double r2_, radius_;
    std::span<const Point> points_;
    std::vector<std::uint32_t>* out_;
    bool first_only_;
    bool found_ = false;
};

// Cell coordinates stay well inside 32 bits, so a query's cell range never wraps.
constexpr double kCellLimit = 1e9;

}  // namespace

// The points sorted by cell, each cell a run of them; cells found through an
// open-addressing table of packed cell keys.
struct PointIndex::Grid {
    double side = 0.0;
    Point origin;                       // the lower left corner of the points' bounds
    std::vector<Point> xy;              // the points in cell order
    std::vector<std::uint32_t> index;   // their indices in the caller's order
    std::vector<std::uint64_t> keys;    // per slot: a cell key, or kEmpty
    std::vector<std::uint32_t> begin, end;  // per slot: the cell's run in xy
    static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

    // The cell coordinate of v (along the axis whose origin is o); none beyond kCellLimit (or not finite).
    // Rounding is monotone, so a coordinate past another never lands in an earlier cell.
    std::optional<std::int64_t> cell(double v, double o) const {
        const double c = std::floor((v - o) / side);
        if (!(std::abs(c) < kCellLimit)) return std::nullopt;
        return static_cast<std::int64_t>(c);
    }
    // The cell coordinate of v clamped into the grid's range (a query may reach past it).
    std::int64_t clamped_cell(double v, double o) const {
        const double c = std::floor((v - o) / side);
        if (std::isnan(c)) return 0;
        return static_cast<std::int64_t>(std::clamp(c, -kCellLimit, kCellLimit));
    }
    static std::uint64_t key(std::int64_t cx, std::int64_t cy) {
        return (std::uint64_t(std::uint32_t(std::int32_t(cx))) << 32) | std::uint32_t(std::int32_t(cy));
    }
    // The slot of key: its own, or the empty one where it would go.
    std::size_t slot(std::uint64_t k) const {
        const std::size_t mask = keys.size() - 1;
        std::size_t s = std::size_t(mix(k)) & mask;
        while (keys[s] != kEmpty && keys[s] != k) s = (s + 1) & mask;
        return s;
    }

    // The grid over points, or none where a cell falls outside kCellLimit.
    static std::optional<Grid> build(const std::vector<Point>& points, double side);

    // Calls visit(k) for every point k of the cells the disc's bounding box
    // meets (every point, where those cells outnumber the occupied ones),
    // until visit returns true.
    template <class Visit>
    void cells_around(const Point& q, double r2, Visit visit) const {
        // Never narrower than the disc: rounding, and squares that underflow to 0
        // (below about 1e-162 every difference passes the test of a tiny r2).
        const double r = std::sqrt(r2) * (1.0 + 1e-9) + 1e-161;
        const std::int64_t x0 = clamped_cell(q.x - r, origin.x), x1 = clamped_cell(q.x + r, origin.x);
        const std::int64_t y0 = clamped_cell(q.y - r, origin.y), y1 = clamped_cell(q.y + r, origin.y);
        if (double(x1 - x0 + 1) * double(y1 - y0 + 1) > double(keys.size())) {
            for (std::uint32_t k = 0; k < xy.size(); ++k)
                if (visit(k)) return;
            return;
        }
        for (std::int64_t cy = y0; cy <= y1; ++cy)
            for (std::int64_t cx = x0; cx <= x1; ++cx) {
                const std::size_t s = slot(key(cx, cy));
                if (keys[s] == kEmpty) continue;
                for (std::uint32_t k = begin[s]; k < end[s]; ++k)
                    if (visit(k)) return;
            }
    }
};

std::optional<PointIndex::Grid> PointIndex::Grid::build(const std::vector<Point>& points, double side) {
    Grid g;
    g.side = side;
    g.origin = points.front();
    for (const Point& p : points) {
        g.origin.x = std::min(g.origin.x, p.x);
        g.origin.y = std::min(g.origin.y, p.y);
    }
    std::vector<std::uint64_t> cell_of(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto cx = g.cell(points[i].x, g.origin.x), cy = g.cell(points[i].y, g.origin.y);
        if (!cx || !cy) return std::nullopt;
        cell_of[i] = key(*cx, *cy);
    }
    std::vector<std::uint32_t> order(points.size());
    std::iota(order.begin(), order.end(), std::uint32_t{0});
    std::sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) {
        return cell_of[l] != cell_of[r] ? cell_of[l] < cell_of[r] : l < r;
    });
    std::size_t cells = 0;
    for (std::size_t i = 0; i < order.size(); ++i) cells += i == 0 || cell_of[order[i]] != cell_of[order[i - 1]];
    g.keys.assign(std::bit_ceil(2 * cells + 2), kEmpty);
    g.begin.resize(g.keys.size());
    g.end.resize(g.keys.size());
    g.xy.resize(points.size());
    g.index.resize(points.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) {
        g.xy[i] = points[order[i]];
        g.index[i] = order[i];
        const std::size_t s = g.slot(cell_of[order[i]]);
        if (g.keys[s] == kEmpty) {
            g.keys[s] = cell_of[order[i]];
            g.begin[s] = i;
        }
        g.end[s] = i + 1;
    }
    return g;
}

struct PointIndex::Impl {
    std::vector<Point> points;
    std::unique_ptr<Tree> tree;
    std::optional<Grid> grid;
};

PointIndex::PointIndex(std::vector<Point> points, double cell_side) : impl_(std::make_unique<Impl>()) {
    impl_->points = std::move(points);
    if (impl_->points.empty()) return;
    if (cell_side > 0.0 && std::isfinite(cell_side)) impl_->grid = Grid::build(impl_->points, cell_side);
    if (impl_->grid) {
        std::vector<Point>().swap(impl_->points);  // the grid holds its own copy, in cell order
        return;
    }
    // Point is two packed doubles: the copy doubles as FLANN's row-major N x 2 matrix.
    static_assert(sizeof(Point) == 2 * sizeof(double));
    flann::Matrix<double> data(reinterpret_cast<double*>(impl_->points.data()), impl_->points.size(), 2);
    impl_->tree = std::make_unique<Tree>(data, flann::KDTreeSingleIndexParams(16, false));
    impl_->tree->buildIndex();
}

PointIndex::~PointIndex() = default;

void PointIndex::within(const Point& q, double r2, std::vector<std::uint32_t>& out) const {
    if (const auto& g = impl_->grid; g) {
        g->cells_around(q, r2, [&](std::uint32_t k) {
            if (squared_length(q, g->xy[k]) <= r2) out.push_back(g->index[k]);
            return false;
        });
        return;
    }
    if (!impl_->tree) return;
    WithinSet set(q, r2, impl_->points, &out, false);
    const double query[2] = {q.x, q.y};
    impl_->tree->findNeighbors(set, query, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED));
}

bool PointIndex::any_within(const Point& q, double r2) const {
    if (const auto& g = impl_->grid; g) {
        bool found = false;
        g->cells_around(q, r2, [&](std::uint32_t k) {
            found = squared_length(q, g->xy[k]) <= r2;
            return found;
        });
        return found;
    }
    if (!impl_->tree) return false;
    WithinSet set(q, r2, impl_->points, nullptr, true);
    const double query[2] = {q.x, q.y};
    impl_->tree->findNeighbors(set, query, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED));
    return set.found();
}

}  // namespace peel::detail
