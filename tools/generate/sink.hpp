// The points of a scene at shuffled ids, and the truth edges between them.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include "peel/generate/scenes.hpp"
#include "peel/types.hpp"
#include "rng.hpp"
#include "shapes.hpp"

namespace peel::generate::detail {

constexpr PointId kNone = std::numeric_limits<PointId>::max();

// Writes points at their shuffled ids and collects the truth edges.
class Sink {
public:
    // Room for n points, with a random permutation of their ids.
    Sink(std::size_t n, Rng& shuffle);

    // Keeps the noise-free position of every point from now on.
    void keep_clean() { scene_.clean.resize(scene_.points.size()); }

    // Stores the next point (clean: its noise-free position, if not p itself); returns its (shuffled) id.
    PointId put(Vec p, const Vec* clean = nullptr) {
        const PointId id = order_[next_++];
        scene_.points[id] = {p.x, p.y};
        if (!scene_.clean.empty()) scene_.clean[id] = clean ? Point{clean->x, clean->y} : Point{p.x, p.y};
        return id;
    }

    // Records a truth edge.
    void link(PointId u, PointId v) {
        const auto [a, b] = std::minmax(u, v);
        auto& slot = links_[a];
        (slot[0] == kNone ? slot[0] : slot[1]) = b;
    }

    // Counts a committed curve.
    void count_curve(const Shape& s);

    // Points stored so far.
    std::size_t used() const { return next_; }

    // Total points.
    std::size_t size() const { return order_.size(); }

    // The finished scene, truth sorted by (a, b).
    Scene finish();

private:
    Scene scene_;
    std::vector<PointId> order_;
    std::vector<std::array<PointId, 2>> links_;
    std::size_t next_ = 0;
};

}  // namespace peel::generate::detail
