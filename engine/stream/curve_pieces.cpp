// Joins final edges into curve pieces: small pieces are merged into large ones.
#include "engine/stream/curve_pieces.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace peel::detail::stream {

void IdMap::rehash(std::size_t capacity) {
    std::vector<Slot> old(capacity, Slot{kEmpty, 0});
    old.swap(slots_);
    mask_ = capacity - 1;
    size_ = 0;
    shift_ = 64 - static_cast<unsigned>(std::countr_zero(capacity));
    for (const Slot& s : old)
        if (s.key != kEmpty) set(s.key, s.value);
}

void IdMap::set(PointId key, std::uint32_t value) {
    if (2 * (size_ + 1) > slots_.size()) rehash(2 * slots_.size());
    std::size_t i = home(key);
    while (slots_[i].key != kEmpty && slots_[i].key != key) i = (i + 1) & mask_;
    if (slots_[i].key == kEmpty) ++size_;
    slots_[i] = Slot{key, value};
}

void IdMap::erase(PointId key) {
    std::size_t i = home(key);
    while (slots_[i].key != key) {
        if (slots_[i].key == kEmpty) return;
        i = (i + 1) & mask_;
    }
    // Backward shift: move up every later slot of the run that may sit at the hole.
    for (std::size_t j = (i + 1) & mask_; slots_[j].key != kEmpty; j = (j + 1) & mask_) {
        const std::size_t h = home(slots_[j].key);
        if (((j - h) & mask_) >= ((j - i) & mask_)) {
            slots_[i] = slots_[j];
            i = j;
        }
    }
    slots_[i].key = kEmpty;
    --size_;
}

void CurvePieces::add_edge(PointId a, const Point& a_xy, PointId b, const Point& b_xy) {
    const std::uint32_t pa = end_of_.find(a), pb = end_of_.find(b);
    const bool at_a = pa != IdMap::kMissing, at_b = pb != IdMap::kMissing;
    if (!at_a && !at_b) return start(a, a_xy, b, b_xy);
    if (!at_b) return extend(pa, a, b, b_xy);
    if (!at_a) return extend(pb, b, a, a_xy);
    if (pa != pb) return join(pa, a, pb, b);
    end_of_.erase(a);
    end_of_.erase(b);
    finish(pa, CurveKind::closed);
}

void CurvePieces::end_final(PointId v) {
    const std::uint32_t p = end_of_.find(v);
    if (p == IdMap::kMissing) throw std::logic_error("curve pieces: a final end that no piece has");
    Piece& piece = pieces_[p];
    (piece.ids.front() == v ? piece.front_final : piece.back_final) = true;
    if (!piece.front_final || !piece.back_final) return;
    end_of_.erase(piece.ids.front());
    end_of_.erase(piece.ids.back());
    finish(p, CurveKind::open);
}

void CurvePieces::start(PointId a, const Point& a_xy, PointId b, const Point& b_xy) {
    std::uint32_t p;
    if (free_.empty()) {
        p = static_cast<std::uint32_t>(pieces_.size());
        pieces_.emplace_back();
    } else {
        p = free_.back();
        free_.pop_back();
    }
    Piece& piece = pieces_[p];
    piece.ids = {a, b};
    piece.xy = {a_xy, b_xy};
    piece.front_final = piece.back_final = false;
    end_of_.set(a, p);
    end_of_.set(b, p);
    held_ += 2;
}

void CurvePieces::extend(std::uint32_t p, PointId a, PointId b, const Point& b_xy) {
    Piece& piece = pieces_[p];
    if (piece.ids.front() == a) {
        piece.ids.push_front(b);
        piece.xy.push_front(b_xy);
        piece.front_final = false;
    } else {
        piece.ids.push_back(b);
        piece.xy.push_back(b_xy);
        piece.back_final = false;
    }
    end_of_.erase(a);
    end_of_.set(b, p);
    ++held_;
}

void CurvePieces::join(std::uint32_t pa, PointId a, std::uint32_t pb, PointId b) {
    if (pieces_[pa].ids.size() < pieces_[pb].ids.size()) {
        std::swap(pa, pb);
        std::swap(a, b);
    }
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
    end_of_.erase(a);
    end_of_.erase(b);
    end_of_.set(at_back ? big.ids.back() : big.ids.front(), pa);
    small.ids.clear();
    small.xy.clear();
    free_.push_back(pb);
    if (big.front_final && big.back_final) {
        end_of_.erase(big.ids.front());
        end_of_.erase(big.ids.back());
        finish(pa, CurveKind::open);
    }
}

void CurvePieces::finish(std::uint32_t p, CurveKind kind) {
    Piece& piece = pieces_[p];
    ids_.assign(piece.ids.begin(), piece.ids.end());
    xy_.assign(piece.xy.begin(), piece.xy.end());
    held_ -= piece.ids.size();
    piece.ids.clear();
    piece.xy.clear();
    free_.push_back(p);
    out_(kind, ids_, xy_);
}

}  // namespace peel::detail::stream
