// Curve pieces of the streaming path: final edges joined into curves as the
// blocks yield them, in any order (the final graph has degree at most 2).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <vector>

#include "peel/curves.hpp"
#include "peel/types.hpp"

namespace peel::detail::stream {

// A map from point ids to 32-bit values, open addressing with linear probing
// (the curve pieces look up two ends an edge: std::unordered_map's nodes were
// a tenth of a curve run).
class IdMap {
public:
    static constexpr std::uint32_t kMissing = ~std::uint32_t{0};

    IdMap() { rehash(16); }
    // The value of key, or kMissing.
    std::uint32_t find(PointId key) const {
        for (std::size_t i = home(key);; i = (i + 1) & mask_) {
            if (slots_[i].key == key) return slots_[i].value;
            if (slots_[i].key == kEmpty) return kMissing;
        }
    }
    // Sets the value of key (key must not be ~0).
    void set(PointId key, std::uint32_t value);
    // Removes key if present.
    void erase(PointId key);
    std::size_t size() const { return size_; }

private:
    static constexpr PointId kEmpty = ~PointId{0};
    struct Slot {
        PointId key;
        std::uint32_t value;
    };
    std::size_t home(PointId key) const { return std::size_t((std::uint64_t(key) * 0x9E3779B97F4A7C15ull) >> shift_); }
    void rehash(std::size_t capacity);

    std::vector<Slot> slots_;
    std::size_t mask_ = 0, size_ = 0;
    unsigned shift_ = 60;
};

// Joins final edges into paths; hands a cycle on as a closed curve when its
// last edge comes, and a path as an open curve once both its ends are final.
class CurvePieces {
public:
    // Receives a finished curve: its vertices in walk order and their coordinates
    // (scratch the receiver may reorder).
    using CurveOut = std::function<void(CurveKind, std::span<PointId>, std::span<Point>)>;

    explicit CurvePieces(CurveOut out) : out_(std::move(out)) {}

    // Adds the final edge a-b (each edge once), with its ends' coordinates.
    void add_edge(PointId a, const Point& a_xy, PointId b, const Point& b_xy);
    // Says that end v (degree 1) has all its edges: its path ends there.
    void end_final(PointId v);
    // Paths not yet handed on, and their vertices.
    std::size_t open_pieces() const { return end_of_.size() / 2; }
    std::size_t open_vertices() const { return held_; }

private:
    struct Piece {
        std::deque<PointId> ids;
        std::deque<Point> xy;
        bool front_final = false, back_final = false;
    };

    // A new piece a-b.
    void start(PointId a, const Point& a_xy, PointId b, const Point& b_xy);
    // Appends b beyond end a of piece p.
    void extend(std::uint32_t p, PointId a, PointId b, const Point& b_xy);
    // Joins the pieces ending at a and b (different pieces) through edge a-b.
    void join(std::uint32_t pa, PointId a, std::uint32_t pb, PointId b);
    // Hands piece p on as a curve of the given kind and frees it.
    void finish(std::uint32_t p, CurveKind kind);

    CurveOut out_;
    std::vector<Piece> pieces_;
    std::vector<std::uint32_t> free_;
    IdMap end_of_;  // each path end: its piece
    std::size_t held_ = 0;
    std::vector<PointId> ids_;  // scratch for finish
    std::vector<Point> xy_;
};

}  // namespace peel::detail::stream
