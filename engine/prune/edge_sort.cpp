// An in-place most-significant-digit radix sort (American flag sort) of
// edges on the 64-bit key (a, b), eight bits a level, from the highest bit
// where the keys differ. It needs no second array (the output formats are
// written while the curves hold the most memory) and takes about a third of
// the time of a comparison sort; the buckets of the first level are sorted in
// parallel. Beside it, a counting sort by the smaller id for edges of a
// known id range.
#include "engine/prune/edge_sort.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <numeric>

#include <tbb/parallel_for.h>

namespace peel::detail {
namespace {

constexpr int kDigitBits = 8;
constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;
constexpr std::size_t kInsertionSortBelow = 32;

std::uint64_t key(const Edge& e) { return std::uint64_t{e.a} << 32 | e.b; }

std::size_t digit(const Edge& e, int shift) { return (key(e) >> shift) & (kBuckets - 1); }

// Sorts a short run by insertion.
void insertion_sort(std::span<Edge> edges) {
    for (std::size_t i = 1; i < edges.size(); ++i) {
        const Edge e = edges[i];
        const std::uint64_t k = key(e);
        std::size_t j = i;
        for (; j > 0 && key(edges[j - 1]) > k; --j) edges[j] = edges[j - 1];
        edges[j] = e;
    }
}

// Starts of the buckets of edges by the digit at shift (kBuckets + 1 entries).
std::array<std::size_t, kBuckets + 1> bucket_starts(std::span<const Edge> edges, int shift) {
    std::array<std::size_t, kBuckets + 1> start{};
    for (const Edge& e : edges) ++start[digit(e, shift) + 1];
    for (std::size_t d = 0; d < kBuckets; ++d) start[d + 1] += start[d];
    return start;
}

// Moves every edge into its bucket by the digit at shift, swapping along cycles.
void permute_into_buckets(std::span<Edge> edges, int shift, const std::array<std::size_t, kBuckets + 1>& start) {
    std::array<std::size_t, kBuckets> next;
    std::copy(start.begin(), start.end() - 1, next.begin());
    for (std::size_t d = 0; d < kBuckets; ++d) {
        while (next[d] < start[d + 1]) {
            Edge e = edges[next[d]];
            std::size_t to = digit(e, shift);
            while (to != d) {
                std::swap(e, edges[next[to]++]);
                to = digit(e, shift);
            }
            edges[next[d]++] = e;
        }
    }
}

// Sorts edges whose keys agree above shift + kDigitBits.
void sort_from(std::span<Edge> edges, int shift) {
    if (edges.size() < kInsertionSortBelow) return insertion_sort(edges);
    const auto start = bucket_starts(edges, shift);
    permute_into_buckets(edges, shift, start);
    if (shift == 0) return;
    const int lower = std::max(0, shift - kDigitBits);
    for (std::size_t d = 0; d < kBuckets; ++d)
        if (start[d + 1] - start[d] > 1) sort_from(edges.subspan(start[d], start[d + 1] - start[d]), lower);
}

}  // namespace

void sort_edges(std::span<Edge> edges) {
    if (edges.size() < kInsertionSortBelow) return insertion_sort(edges);
    std::uint64_t differ = 0;
    for (const Edge& e : edges) differ |= key(e) ^ key(edges[0]);
    if (differ == 0) return;
    const int top = static_cast<int>(std::bit_width(differ));  // keys agree from bit `top` up
    const int shift = std::max(0, top - kDigitBits);
    const auto start = bucket_starts(edges, shift);
    permute_into_buckets(edges, shift, start);
    if (shift == 0) return;
    const int lower = std::max(0, shift - kDigitBits);
    tbb::parallel_for(std::size_t{0}, kBuckets, [&](std::size_t d) {
        if (start[d + 1] - start[d] > 1) sort_from(edges.subspan(start[d], start[d + 1] - start[d]), lower);
    }, tbb::simple_partitioner{});
}

void sort_edges_by_smaller(std::vector<Edge>& edges, PointId first, PointId end) {
    std::vector<std::size_t> slot(std::size_t{end - first} + 1, 0);  // becomes: one past the last slot of each id
    for (const Edge& e : edges) ++slot[e.a - first + 1];
    std::partial_sum(slot.begin(), slot.end(), slot.begin());
    std::vector<Edge> sorted(edges.size());
    for (const Edge& e : edges) sorted[slot[e.a - first]++] = e;
    for (std::size_t a = 0, begin = 0; a + first < end; begin = slot[a++])
        if (slot[a] - begin > 1) insertion_sort(std::span<Edge>(sorted).subspan(begin, slot[a] - begin));
    edges.swap(sorted);
}

}  // namespace peel::detail
