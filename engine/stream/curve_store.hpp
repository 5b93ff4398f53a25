// The curves of a streaming run on disk: finished curves as they come, then
// nested band by band in x and handed out in the in-memory curve order.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "engine/stream/spill.hpp"
#include "peel/stream.hpp"

namespace peel::detail::stream {

// Finished curves and isolated points, kept in spill files; nest() once after
// the last add, then the StreamedCurves visits.
class CurveStore final : public StreamedCurves {
public:
    // band_cuts: ascending x values that cut the plane into the nesting bands
    // (each about as many points as memory allows); points: the input size.
    CurveStore(const std::string& folder, std::vector<double> band_cuts, std::size_t points);

    // Keeps a finished curve, given in walk order (any start, any direction);
    // puts ids and xy into its canonical start and direction in place.
    void add_curve(CurveKind kind, std::span<PointId> ids, std::span<Point> xy);
    // Keeps an isolated point.
    void add_isolated(PointId id, const Point& xy);
    // Finds every closed curve's parent and depth and the curve order.
    void nest();
    // Calls progress with the fraction of the curves visited so far, now and then, during the visits.
    void on_progress(std::function<void(double)> progress) { progress_ = std::move(progress); }

    std::size_t closed() const { return closed_count_; }
    std::size_t holes() const { return holes_; }
    std::size_t isolated() const override { return isolated_; }
    std::uint64_t bytes() const { return curves_.size() + buffer_.size() + bands_.bytes() + isolated_lists_.bytes(); }

    std::size_t size() const override { return index_.size(); }
    void for_each_curve(const std::function<void(std::size_t, const Curve&)>& visit) const override;
    void for_each_shape(const std::function<void(const Curve&, std::span<const Curve>)>& visit) const override;
    void for_each_isolated(const std::function<void(std::span<const PointId>, std::span<const Point>)>& visit) const override;

    // One record of the nesting: a closed curve's first vertex (a query) or
    // one of its edges, lo = a and hi = b in (x, y) order.
    struct NestRecord {
        Point a, b;
        std::uint32_t curve;  // closed-curve number
        std::uint8_t query;   // 1: a is the curve's first vertex
        std::uint8_t above;   // edges: the curve's interior is above it
    };

private:
    static constexpr std::uint32_t kNone = ~std::uint32_t{0};

    // Where a curve is kept and what sorts it.
    struct Entry {
        Point first;             // its first vertex (canonical start)
        std::uint64_t offset;    // ids, then coordinates, in the curve file
        std::uint32_t count;
        std::uint32_t closed;    // closed-curve number, or kNone (open)
        bool ccw;                // closed: as kept, counter-clockwise
    };

    // The nesting band holding x.
    std::size_t band_of(double x) const;
    // Sets parent and depth of the curves whose first vertex is among queries,
    // from the edges that may lie below them (in this band or reaching into it).
    void nest_band(const std::vector<NestRecord>& edges, std::vector<NestRecord>& queries);
    // Writes the buffered curve bytes to the file.
    void flush();
    // Reads curve e into ids and xy, oriented for its depth.
    void read(const Entry& e, std::vector<PointId>& ids, std::vector<Point>& xy) const;
    // Reports k of the curves visited, every few thousand.
    void visited(std::size_t k) const {
        if (progress_ && k % 4096 == 0) progress_(double(k) / double(order_.size()));
    }
    // The curve-order rank of every closed curve.
    std::vector<std::uint32_t> rank_of_closed() const;
    // Curve e, k-th in curve order, on ids and xy; rank: rank_of_closed().
    Curve curve(const Entry& e, std::size_t k, const std::vector<std::uint32_t>& rank, std::span<const PointId> ids,
                std::span<const Point> xy) const;
    // Depth of closed curve k.
    int depth(std::uint32_t closed) const { return depth_[closed]; }

    std::vector<double> cuts_;
    SpillFile curves_;
    std::vector<char> buffer_;
    RecordLists<NestRecord> bands_;
    RecordLists<SpilledPoint> isolated_lists_;  // by id slice
    std::vector<Entry> index_;
    std::vector<std::uint32_t> parent_;  // per closed curve: enclosing closed curve or kNone
    std::vector<int> depth_;
    std::vector<std::uint32_t> order_;   // index_ positions in curve order
    std::function<void(double)> progress_;
    std::size_t closed_count_ = 0, holes_ = 0, isolated_ = 0;
};

}  // namespace peel::detail::stream
