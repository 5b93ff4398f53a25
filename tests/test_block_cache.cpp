// The peel program's cache of freed large blocks: reuse, splitting and
// joining of ranges, and a mapped total that never passes the peak of live blocks.
#include <cstdint>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "tools/peel/block_cache.hpp"

namespace {

constexpr std::size_t kUnit = std::size_t{2} << 20;

// Address space that is counted, never touched: mappings are handed out from a
// counter, so the cache's bookkeeping can be checked without memory behind it.
struct CountedPages {
    struct Tally {
        std::uintptr_t next = kUnit;  // never 0
        std::size_t mapped = 0, maps = 0, unmaps = 0;
        std::size_t fail_after = ~std::size_t{0};  // maps that succeed before one fails
    };
    Tally* tally;

    void* map(std::size_t bytes) const {
        if (tally->maps == tally->fail_after) {
            tally->fail_after = ~std::size_t{0};
            return nullptr;
        }
        ++tally->maps;
        tally->mapped += bytes;
        const std::uintptr_t at = tally->next;
        tally->next += bytes + kUnit;  // a gap: separate mappings never touch
        return reinterpret_cast<void*>(at);
    }
    void unmap(void*, std::size_t bytes) const {
        ++tally->unmaps;
        tally->mapped -= bytes;
    }
};

using Cache = peel::cli::BlockCache<CountedPages>;

}  // namespace

TEST_CASE("a freed block is handed out again without a new mapping", "[block_cache]") {
    CountedPages::Tally tally;
    Cache cache(CountedPages{&tally});
    void* a = cache.take(4 * kUnit);
    cache.give(a, 4 * kUnit);
    CHECK(cache.cached() == 4 * kUnit);
    CHECK(cache.take(4 * kUnit) == a);
    CHECK(tally.maps == 1);
    CHECK(cache.live() == 4 * kUnit);
    CHECK(cache.cached() == 0);
}

TEST_CASE("a larger free range is split, and the pieces join again when given back", "[block_cache]") {
    CountedPages::Tally tally;
    Cache cache(CountedPages{&tally});
    void* whole = cache.take(8 * kUnit);
    cache.give(whole, 8 * kUnit);
    void* first = cache.take(3 * kUnit);
    void* second = cache.take(5 * kUnit);
    CHECK(first == whole);
    CHECK(reinterpret_cast<std::uintptr_t>(second) == reinterpret_cast<std::uintptr_t>(whole) + 3 * kUnit);
    CHECK(tally.maps == 1);
    cache.give(second, 5 * kUnit);
    cache.give(first, 3 * kUnit);
    CHECK(cache.ranges() == 1);
    CHECK(cache.take(8 * kUnit) == whole);
    CHECK(tally.maps == 1);
}

TEST_CASE("the smallest free range that fits is used", "[block_cache]") {
    CountedPages::Tally tally;
    Cache cache(CountedPages{&tally});
    void* big = cache.take(6 * kUnit);
    void* small = cache.take(2 * kUnit);
    cache.give(big, 6 * kUnit);
    cache.give(small, 2 * kUnit);
    CHECK(cache.take(2 * kUnit) == small);
    CHECK(cache.take(6 * kUnit) == big);
}

TEST_CASE("mapped memory never passes the peak of live blocks", "[block_cache]") {
    CountedPages::Tally tally;
    Cache cache(CountedPages{&tally});
    std::mt19937 random(7);
    std::uniform_int_distribution<std::size_t> units(1, 40);
    std::vector<std::pair<void*, std::size_t>> held;
    std::size_t peak_live = 0;
    for (int step = 0; step < 5000; ++step) {
        if (held.empty() || random() % 2) {
            const std::size_t bytes = units(random) * kUnit;
            held.emplace_back(cache.take(bytes), bytes);
        } else {
            const std::size_t k = random() % held.size();
            cache.give(held[k].first, held[k].second);
            held.erase(held.begin() + static_cast<std::ptrdiff_t>(k));
        }
        peak_live = std::max(peak_live, cache.live());
        REQUIRE(tally.mapped == cache.live() + cache.cached());
        REQUIRE(tally.mapped <= peak_live);
    }
    CHECK(tally.maps < 2500);  // most blocks came from the cache
}

TEST_CASE("a failed mapping gives the cached ranges back and tries once more", "[block_cache]") {
    CountedPages::Tally tally;
    Cache cache(CountedPages{&tally});
    void* a = cache.take(10 * kUnit);
    void* b = cache.take(10 * kUnit);
    void* c = cache.take(2 * kUnit);
    cache.take(kUnit);  // stays live
    cache.give(a, 10 * kUnit);
    cache.give(b, 10 * kUnit);
    cache.give(c, 2 * kUnit);
    // 11 units fit no range: the two of 10 go to stay within the peak, the
    // mapping fails, the last range goes too and the second try succeeds.
    tally.fail_after = tally.maps;
    CHECK(cache.take(11 * kUnit) != nullptr);
    CHECK(cache.cached() == 0);
    CHECK(tally.mapped == 12 * kUnit);
    tally.fail_after = tally.maps;
    CHECK(cache.take(32 * kUnit) == nullptr);  // nothing cached to give back: the failure stands
    CHECK(cache.live() == 12 * kUnit);
}
