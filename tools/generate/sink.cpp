// The points of a scene at shuffled ids (see sink.hpp).
#include "sink.hpp"

#include <algorithm>
#include <numeric>
#include <utility>

namespace peel::generate::detail {

// Room for n points, with a random permutation of their ids.
Sink::Sink(std::size_t n, Rng& shuffle) : order_(n), links_(n, {kNone, kNone}) {
    scene_.points.resize(n);
    std::iota(order_.begin(), order_.end(), PointId{0});
    for (std::size_t i = n; i > 1; --i) std::swap(order_[i - 1], order_[shuffle.below(i)]);
}

// Counts a committed curve.
void Sink::count_curve(const Shape& s) {
    ++(is_closed(s.form) ? scene_.closed_curves : scene_.open_curves);
    if (s.form == Form::figure8) ++scene_.crossings;
}

// The finished scene, truth sorted by (a, b).
Scene Sink::finish() {
    std::size_t edges = 0;
    for (const auto& slot : links_) edges += (slot[0] != kNone) + (slot[1] != kNone);
    scene_.truth.reserve(edges);
    for (std::size_t a = 0; a < links_.size(); ++a) {
        auto slot = links_[a];
        if (slot[1] < slot[0]) std::swap(slot[0], slot[1]);
        for (const PointId b : slot)
            if (b != kNone) scene_.truth.push_back({static_cast<PointId>(a), b});
    }
    return std::move(scene_);
}

}  // namespace peel::generate::detail
