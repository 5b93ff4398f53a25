// Joins final edges into curve pieces: small pieces are merged into large ones.
#include "engine/stream/curve_pieces.hpp"

#include <algorithm>
#include <stdexcept>

namespace peel::stream {

void CurvePieces::add_edge(PointId a, const Point& a_xy, PointId b, const Point& b_xy) {
    const auto ia = end_of_.find(a), ib = end_of_.find(b);
    const bool at_a = ia != end_of_.end(), at_b = ib != end_of_.end();
    if (!at_a && !at_b) return start(a, a_xy, b, b_xy);
    if (!at_b) return extend(ia->second, a, b, b_xy);
    if (!at_a) return extend(ib->second, b, a, a_xy);
    const std::uint32_t pa = ia->second, pb = ib->second;
    if (pa != pb) return join(pa, a, pb, b);
    end_of_.erase(a), end_of_.erase(b);
    finish(pa, CurveKind::closed);
}

void CurvePieces::end_final(PointId v) {
    const auto it = end_of_.find(v);
    if (it == end_of_.end()) throw std::logic_error("curve pieces: a final end that no piece has");
    Piece& piece = pieces_[it->second];
    (piece.ids.front() == v ? piece.front_final : piece.back_final) = true;
    if (!piece.front_final || !piece.back_final) return;
    const std::uint32_t p = it->second;
    end_of_.erase(piece.ids.front()), end_of_.erase(piece.ids.back());
    finish(p, CurveKind::open);
}

void CurvePieces::start(PointId a, const Point& a_xy, PointId b, const Point& b_xy) {
    std::uint32_t p;
    if (free_.empty()) p = static_cast<std::uint32_t>(pieces_.size()), pieces_.emplace_back();
    else p = free_.back(), free_.pop_back();
    Piece& piece = pieces_[p];
    piece.ids = {a, b}, piece.xy = {a_xy, b_xy};
    piece.front_final = piece.back_final = false;
    end_of_[a] = p, end_of_[b] = p;
    held_ += 2;
}

void CurvePieces::extend(std::uint32_t p, PointId a, PointId b, const Point& b_xy) {
    Piece& piece = pieces_[p];
    if (piece.ids.front() == a) piece.ids.push_front(b), piece.xy.push_front(b_xy), piece.front_final = false;
    else piece.ids.push_back(b), piece.xy.push_back(b_xy), piece.back_final = false;
    end_of_.erase(a);
    end_of_[b] = p;
    ++held_;
}

void CurvePieces::join(std::uint32_t pa, PointId a, std::uint32_t pb, PointId b) {
    if (pieces_[pa].ids.size() < pieces_[pb].ids.size()) std::swap(pa, pb), std::swap(a, b);
    Piece &big = pieces_[pa], &small = pieces_[pb];
    // Turn small so that b is its first vertex when appended at big's back, its last when prepended.
    const bool at_back = big.ids.back() == a;
    const bool b_first = small.ids.front() == b;
    const bool small_final = b_first ? small.back_final : small.front_final;  // small's far end
    if (at_back == b_first) {
        big.ids.insert(at_back ? big.ids.end() : big.ids.begin(), small.ids.begin(), small.ids.end());
        big.xy.insert(at_back ? big.xy.end() : big.xy.begin(), small.xy.begin(), small.xy.end());
    } else {
        big.ids.insert(at_back ? big.ids.end() : big.ids.begin(), small.ids.rbegin(), small.ids.rend());
        big.xy.insert(at_back ? big.xy.end() : big.xy.begin(), small.xy.rbegin(), small.xy.rend());
    }
    (at_back ? big.back_final : big.front_final) = small_final;
    end_of_.erase(a), end_of_.erase(b);
    end_of_[at_back ? big.ids.back() : big.ids.front()] = pa;
    small.ids.clear(), small.xy.clear();
    free_.push_back(pb);
    if (big.front_final && big.back_final) {
        end_of_.erase(big.ids.front()), end_of_.erase(big.ids.back());
        finish(pa, CurveKind::open);
    }
}

void CurvePieces::finish(std::uint32_t p, CurveKind kind) {
    Piece& piece = pieces_[p];
    ids_.assign(piece.ids.begin(), piece.ids.end());
    xy_.assign(piece.xy.begin(), piece.xy.end());
    held_ -= piece.ids.size();
    piece.ids.clear(), piece.xy.clear();
    free_.push_back(p);
    out_(kind, ids_, xy_);
}

}  // namespace peel::stream
