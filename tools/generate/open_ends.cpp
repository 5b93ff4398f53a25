// The guard of the open curves (see open_ends.hpp); the shapes that make it
// possible are described in cell_shapes.cpp.
//
// Peel joins two curve ends p, q only if no point lies in the disk with diameter
// pq (otherwise pq is the longest edge of its Delaunay triangle on that side, or
// not a Delaunay edge at all). Every other wrong edge touches an interior sample,
// whose two curve edges are shorter, so checking end pairs is enough. A pair more
// than kFarPair cells apart always holds the whole curve group of the midpoint's
// cell in that disk; nearer pairs are checked on the actual samples.
#include "open_ends.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "cell_shapes.hpp"

namespace peel::generate::detail {
namespace {

constexpr int kWitness = 48;       // coarse points per shape (endpoint guard)
constexpr double kFarPair = 3.0;   // endpoint pairs this far apart (cells) are safe

// Re-draws open curves until no two curve ends see each other across an empty disk.
class EndGuard {
public:
    // A guard over a layout and its held samples; closed shapes start settled.
    EndGuard(Layout& lay, CurveSamples& cs, std::uint64_t seed, Rng& rng)
        : lay_(lay), cs_(cs), seed_(seed), rng_(rng), settled_(lay.shapes.size(), 1) {
        margin_ = 0.5 * lay.spacing;  // covers lattice rounding of the ends and the witness
        for (std::size_t i = 0; i < lay.shapes.size(); ++i) {
            if (is_closed(lay.shapes[i].form)) continue;
            settled_[i] = 0;
            if (lay.shapes[i].plugged) settled_[i + 1] = 0;
        }
    }

    // Settles every open curve, re-drawing its turn and position; closes hopeless ones.
    void run() {
        for (std::size_t i = 0; i < lay_.shapes.size(); ++i) {
            if (settled_[i]) continue;
            for (int attempt = 0; attempt < kAttempts && !shape_ok(i); ++attempt) redraw(i);
            if (!shape_ok(i)) close_group(i);  // not seen in practice; keeps the scene correct
            settled_[i] = 1;
            if (lay_.shapes[i].plugged) settled_[i + 1] = 1;
        }
    }

private:
    static constexpr int kAttempts = 64;

    // Distance from open shape i's centre to the farthest point of it and its plug.
    double group_reach(std::size_t i) const {
        const Shape& s = lay_.shapes[i];
        if (!s.plugged) return s.extent;
        return std::max(s.extent, std::sqrt(norm2(s.plug_at)) + lay_.shapes[i + 1].extent);
    }

    // Gives open shape i (and its plug) a new turn and position in its cell.
    void redraw(std::size_t i) {
        Shape& s = lay_.shapes[i];
        ++lay_.redraws;
        s.centre = cell_middle(lay_, s.cell) + jitter_offset(group_reach(i), kHalfBox * lay_.cell, rng_);
        turn_open(lay_.shapes, i, rng_, lay_.open_dir);
        resample(i);
        if (s.plugged) resample(i + 1);
    }

    // Replaces open shape i by a circle of its length (its plug by a concentric one).
    void close_group(std::size_t i) {
        Shape& s = lay_.shapes[i];
        s.form = Form::circle;
        s.a = s.length / (2.0 * kPi);
        s.extent = s.a;
        resample(i);
        if (s.plugged) {
            Shape& plug = lay_.shapes[i + 1];
            plug.centre = s.centre;
            plug.a = std::min(plug.a, s.a - kGap * lay_.cell);
            plug.extent = plug.a;
            resample(i + 1);
        }
        s.plugged = false;
        ++lay_.closed_fallbacks;
    }

    // Re-samples shape i after a change.
    void resample(std::size_t i) {
        sample_shape(lay_.shapes[i], i, seed_, 0.0, scratch_, cs_.data(i));
    }

    // The two end samples of open shape k.
    std::array<Vec, 2> ends(std::size_t k) const {
        return {cs_.data(k)[0], cs_.data(k)[lay_.shapes[k].samples - 1]};
    }

    // Whether the ends of shape i are safe against its own and settled neighbours' ends.
    bool shape_ok(std::size_t i) const {
        const Shape& s = lay_.shapes[i];
        const std::array<Vec, 2> mine = ends(i);
        if (!witnessed(mine[0], mine[1], i)) return false;
        const auto g = static_cast<std::int64_t>(lay_.grid);
        const auto cx = static_cast<std::int64_t>(s.cell % lay_.grid);
        const auto cy = static_cast<std::int64_t>(s.cell / lay_.grid);
        const double far2 = kFarPair * kFarPair * lay_.cell * lay_.cell;
        for (std::int64_t y = std::max<std::int64_t>(0, cy - 3); y <= std::min(g - 1, cy + 3); ++y) {
            for (std::int64_t x = std::max<std::int64_t>(0, cx - 3); x <= std::min(g - 1, cx + 3); ++x) {
                const auto cell = static_cast<std::size_t>(y * g + x);
                for (std::size_t j = lay_.cell_begin[cell]; j < lay_.cell_begin[cell + 1]; ++j) {
                    if (j == i || is_closed(lay_.shapes[j].form) || !settled_[j]) continue;
                    for (const Vec q : ends(j))
                        for (const Vec p : mine)
                            if (norm2(p - q) < far2 && !witnessed(p, q, i)) return false;
                }
            }
        }
        return true;
    }

    // Whether a sample of a settled shape or of shape i lies well inside the disk with diameter pq.
    bool witnessed(Vec p, Vec q, std::size_t i) const {
        const Vec m = (p + q) * 0.5;
        const double r = std::sqrt(norm2(p - q)) / 2.0 - margin_;
        if (r <= 0.0) return false;
        if (lay_.has_block && block_reaches(m, r)) return true;
        const auto last = static_cast<double>(lay_.grid - 1);
        const auto cell_of = [&](double v) {
            return static_cast<std::size_t>(std::clamp(std::floor(v / lay_.cell), 0.0, last));
        };
        for (std::size_t y = cell_of(m.y - r); y <= cell_of(m.y + r); ++y) {
            for (std::size_t x = cell_of(m.x - r); x <= cell_of(m.x + r); ++x) {
                const std::size_t cell = y * lay_.grid + x;
                for (std::size_t k = lay_.cell_begin[cell]; k < lay_.cell_begin[cell + 1]; ++k)
                    if ((settled_[k] || k == i || (k == i + 1 && lay_.shapes[i].plugged)) && reaches(k, m, r))
                        return true;
            }
        }
        return false;
    }

    // Whether a sample of shape k lies within r of m: exactly for held samples, else
    // on a coarse polyline with a margin of 3 spacings (a sample lies within 3/4 spacing).
    bool reaches(std::size_t k, Vec m, double r) const {
        const Shape& s = lay_.shapes[k];
        const double reach = r + s.extent + 2.0 * lay_.spacing;
        if (norm2(s.centre - m) >= reach * reach) return false;
        if (cs_.has(k)) {
            const Vec* v = cs_.data(k);
            for (std::size_t n = 0; n < s.samples; ++n)
                if (norm2(v[n] - m) < r * r) return true;
            return false;
        }
        const double inner = r - 3.0 * lay_.spacing;
        for (int w = 0; w < kWitness && inner > 0.0; ++w)
            if (norm2(shape_point(s, (w + 0.5) / kWitness) - m) < inner * inner) return true;
        return false;
    }

    // Whether the lattice block comes within r of m (its points are 1/sigma apart).
    bool block_reaches(Vec m, double r) const {
        const Block& bl = lay_.block;
        const Vec near{std::clamp(m.x, bl.lo.x, bl.hi.x), std::clamp(m.y, bl.lo.y, bl.hi.y)};
        const double slack = 1.0 / lay_.sigma;
        return r > slack && norm2(near - m) < (r - slack) * (r - slack);
    }

    Layout& lay_;
    CurveSamples& cs_;
    std::uint64_t seed_;
    Rng& rng_;
    std::vector<char> settled_;
    double margin_ = 0.0;
    Scratch scratch_;
};

}  // namespace

// Runs the guard over the whole layout.
void guard_open_ends(Layout& lay, CurveSamples& cs, std::uint64_t seed, Rng& rng) {
    EndGuard(lay, cs, seed, rng).run();
}

}  // namespace peel::generate::detail
