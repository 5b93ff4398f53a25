// The FLANN kd-tree behind PointIndex.
#include "engine/noise/point_index.hpp"

#include <cmath>
#include <limits>

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>

#include "engine/geometry/edge_order.hpp"

namespace peel {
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

}  // namespace

struct PointIndex::Impl {
    std::vector<Point> points;
    std::unique_ptr<Tree> tree;
};

PointIndex::PointIndex(std::vector<Point> points) : impl_(std::make_unique<Impl>()) {
    impl_->points = std::move(points);
    if (impl_->points.empty()) return;
    // Point is two packed doubles: the copy doubles as FLANN's row-major N x 2 matrix.
    static_assert(sizeof(Point) == 2 * sizeof(double));
    flann::Matrix<double> data(reinterpret_cast<double*>(impl_->points.data()), impl_->points.size(), 2);
    impl_->tree = std::make_unique<Tree>(data, flann::KDTreeSingleIndexParams(16, false));
    impl_->tree->buildIndex();
}

PointIndex::~PointIndex() = default;

void PointIndex::within(const Point& q, double r2, std::vector<std::uint32_t>& out) const {
    if (!impl_->tree) return;
    WithinSet set(q, r2, impl_->points, &out, false);
    const double query[2] = {q.x, q.y};
    impl_->tree->findNeighbors(set, query, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED));
}

bool PointIndex::any_within(const Point& q, double r2) const {
    if (!impl_->tree) return false;
    WithinSet set(q, r2, impl_->points, nullptr, true);
    const double query[2] = {q.x, q.y};
    impl_->tree->findNeighbors(set, query, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED));
    return set.found();
}

}  // namespace peel
