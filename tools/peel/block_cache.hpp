// Freed large blocks kept for reuse by the peel program's operator new.
//
// On the virtual machines peel runs on, the first touch of a fresh page costs
// more than most work done on it (a fault, the kernel zeroing the page, the
// hypervisor backing it: 0.3 GB/s with 4 KiB pages, 0.6 GB/s with huge pages,
// against 20 GB/s for a page already touched), and the pipeline frees and
// allocates arrays of similar sizes stage after stage. Freed ranges are kept,
// joined with the free ranges beside them, and handed out again (split when
// larger than asked). The cache never lets the mapped total pass the largest
// total of live blocks seen so far, so peak memory stays what it would be
// without it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <mutex>

namespace peel::cli {

// Pages maps and unmaps address space: `void* map(std::size_t)` (nullptr when
// it cannot) and `void unmap(void*, std::size_t)`. Sizes are multiples of the
// mapping unit the caller chose.
template <class Pages>
class BlockCache {
public:
    constexpr explicit BlockCache(Pages pages = {}) : pages_(pages) {}

    // A block of `bytes`: from a cached range when one is large enough, else newly mapped (nullptr when mapping fails).
    void* take(std::size_t bytes) {
        const std::lock_guard<std::mutex> lock(mutex_);
        void* block = take_cached(bytes);
        if (!block) block = map_fresh(bytes);
        if (!block) return nullptr;
        live_ += bytes;
        if (live_ > peak_live_) peak_live_ = live_;
        return block;
    }

    // Takes back a block that take(bytes) handed out.
    void give(void* block, std::size_t bytes) {
        const std::lock_guard<std::mutex> lock(mutex_);
        live_ -= bytes;
        const auto begin = reinterpret_cast<std::uintptr_t>(block);
        if (keep(begin, begin + bytes)) cached_ += bytes;
        else pages_.unmap(block, bytes);
    }

    // Bytes handed out and not given back.
    std::size_t live() const { return live_; }
    // Bytes held for reuse.
    std::size_t cached() const { return cached_; }
    // Free ranges held (after joining neighbours).
    std::size_t ranges() const { return count_; }

private:
    struct Range {
        std::uintptr_t begin, end;
        std::size_t size() const { return end - begin; }
    };
    static constexpr std::size_t kMaxRanges = 128;

    // The front of the smallest cached range that holds `bytes`, or nullptr.
    void* take_cached(std::size_t bytes) {
        std::size_t best = count_;
        for (std::size_t i = 0; i < count_; ++i)
            if (ranges_[i].size() >= bytes && (best == count_ || ranges_[i].size() < ranges_[best].size())) best = i;
        if (best == count_) return nullptr;
        const std::uintptr_t begin = ranges_[best].begin;
        ranges_[best].begin += bytes;
        if (ranges_[best].size() == 0) erase(best);
        cached_ -= bytes;
        return reinterpret_cast<void*>(begin);
    }

    // Maps `bytes` anew, first unmapping cached ranges (largest first) so that
    // live, cached and new bytes stay within the peak of live bytes so far.
    void* map_fresh(std::size_t bytes) {
        const std::size_t bound = live_ + bytes > peak_live_ ? live_ + bytes : peak_live_;
        while (count_ > 0 && live_ + cached_ + bytes > bound) release(largest());
        void* block = pages_.map(bytes);
        if (!block && count_ > 0) {
            while (count_ > 0) release(largest());
            block = pages_.map(bytes);
        }
        return block;
    }

    // Adds [begin, end) to the free ranges, joined with those it touches; false when the table is full.
    bool keep(std::uintptr_t begin, std::uintptr_t end) {
        std::size_t at = 0;
        while (at < count_ && ranges_[at].begin < begin) ++at;
        const bool joins_left = at > 0 && ranges_[at - 1].end == begin;
        const bool joins_right = at < count_ && ranges_[at].begin == end;
        if (joins_left && joins_right) {
            ranges_[at - 1].end = ranges_[at].end;
            erase(at);
        } else if (joins_left) {
            ranges_[at - 1].end = end;
        } else if (joins_right) {
            ranges_[at].begin = begin;
        } else {
            if (count_ == kMaxRanges) return false;
            for (std::size_t i = count_; i > at; --i) ranges_[i] = ranges_[i - 1];
            ranges_[at] = Range{begin, end};
            ++count_;
        }
        return true;
    }

    std::size_t largest() const {
        std::size_t best = 0;
        for (std::size_t i = 1; i < count_; ++i)
            if (ranges_[i].size() > ranges_[best].size()) best = i;
        return best;
    }

    void release(std::size_t i) {
        cached_ -= ranges_[i].size();
        pages_.unmap(reinterpret_cast<void*>(ranges_[i].begin), ranges_[i].size());
        erase(i);
    }

    void erase(std::size_t i) {
        for (std::size_t k = i + 1; k < count_; ++k) ranges_[k - 1] = ranges_[k];
        --count_;
    }

    std::mutex mutex_;
    Pages pages_;
    std::array<Range, kMaxRanges> ranges_{};  // free ranges, ascending by address, none touching another
    std::size_t count_ = 0;
    std::size_t live_ = 0, cached_ = 0, peak_live_ = 0;
};

}  // namespace peel::cli
