// Curve pieces of the streaming path: final edges joined into curves as the
// blocks yield them, in any order (the final graph has degree at most 2).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <unordered_map>
#include <vector>

#include "peel/curves.hpp"
#include "peel/types.hpp"

namespace peel::stream {

// Joins final edges into paths; hands a cycle on as a closed curve when its
// last edge comes, and a path as an open curve once both its ends are final.
class CurvePieces {
public:
    // Receives a finished curve: its vertices in walk order and their coordinates.
    using CurveOut = std::function<void(CurveKind, std::span<const PointId>, std::span<const Point>)>;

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
    std::unordered_map<PointId, std::uint32_t> end_of_;  // each path end: its piece
    std::size_t held_ = 0;
    std::vector<PointId> ids_;  // scratch for finish
    std::vector<Point> xy_;
};

}  // namespace peel::stream
