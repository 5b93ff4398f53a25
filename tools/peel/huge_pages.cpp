// Global operator new/delete for the peel program: large blocks are mapped
// with transparent huge pages and, once freed, kept for the next large
// allocations (tools/peel/block_cache.hpp). The pipeline allocates arrays of
// hundreds of megabytes stage after stage; with 4 KiB pages the first touch
// of each page costs a fault, which on virtual machines dominates stages that
// only stream through memory. Small blocks go to malloc as usual. (Only the
// executable does this; the libraries leave allocation to their users.)
// Under AddressSanitizer the replacement is left out, so that its allocator
// checks every block, large ones included.
#if !defined(__SANITIZE_ADDRESS__)
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

#include "block_cache.hpp"

namespace {

constexpr std::size_t kLargeBlock = std::size_t{4} << 20;
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::uint64_t kMapped = 0x7065656c6d617070;  // marks a mapped block

// Sits in front of every block so delete knows how it was made; keeps 16-byte alignment.
struct alignas(16) Header {
    std::uint64_t size;
    std::uint64_t kind;
};

// Anonymous mappings hinted for huge pages.
struct HugePages {
    void* map(std::size_t bytes) const {
        void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) return nullptr;
#ifdef MADV_HUGEPAGE
        ::madvise(p, bytes, MADV_HUGEPAGE);
#endif
        return p;
    }
    void unmap(void* p, std::size_t bytes) const { ::munmap(p, bytes); }
};

using Cache = peel::cli::BlockCache<HugePages>;

// The program's cache, never destroyed: blocks may be freed by static destructors.
Cache& cache() {
    alignas(Cache) static unsigned char storage[sizeof(Cache)];
    static Cache* const instance = new (storage) Cache();
    return *instance;
}

// A large block in whole huge pages, its header in front.
void* map_block(std::size_t size) {
    const std::size_t total = (size + sizeof(Header) + kHugePage - 1) / kHugePage * kHugePage;
    void* p = cache().take(total);
    return p ? new (p) Header{total, kMapped} : nullptr;
}

}  // namespace

void* operator new(std::size_t size) {
    void* block = size >= kLargeBlock ? map_block(size) : std::malloc(size + sizeof(Header));
    if (!block) throw std::bad_alloc();
    if (size < kLargeBlock) new (block) Header{size, 0};
    return static_cast<Header*>(block) + 1;
}

void operator delete(void* ptr) noexcept {
    if (!ptr) return;
    Header* header = static_cast<Header*>(ptr) - 1;
    if (header->kind == kMapped) cache().give(header, header->size);
    else std::free(header);
}

void operator delete(void* ptr, std::size_t) noexcept { ::operator delete(ptr); }

#endif  // !defined(__SANITIZE_ADDRESS__)
